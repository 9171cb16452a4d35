#include "sweep_runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <deque>
#include <map>
#include <stdexcept>

#include "child_process.hpp"

namespace eco::sweep {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

constexpr int kTermGrace_s = 10;  // a child that ignores SIGTERM this long gets SIGKILL

// Blocks the signals the pool waits for (sigwaitinfo) and restores mask and SIGCHLD's action on exit. Waiting
// on blocked signals instead of handling them leaves no window between "is anything pending" and "wait".
class SignalScope {
 public:
  SignalScope() {
    sigemptyset(&set_);
    // SIGCHLD at its default action: inherited as ignored, the kernel would reap the children itself and
    // the pool would never hear of them.
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    sigaction(SIGCHLD, &dfl, &old_chld_);
    sigaddset(&set_, SIGCHLD);
    // A stop signal the caller ignores stays ignored (`nohup ecodrive sweep` must survive the hangup).
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction now {};
      sigaction(sig, nullptr, &now);
      if (now.sa_handler != SIG_IGN) sigaddset(&set_, sig);
    }
    sigprocmask(SIG_BLOCK, &set_, &old_mask_);
  }
  ~SignalScope() {
    // Take what is pending, so that unblocking does not run a default action (a late SIGINT would kill us
    // between the finished pool and the results).
    timespec zero{0, 0};
    while (sigtimedwait(&set_, nullptr, &zero) > 0) {
    }
    sigprocmask(SIG_SETMASK, &old_mask_, nullptr);
    sigaction(SIGCHLD, &old_chld_, nullptr);
  }
  SignalScope(const SignalScope&) = delete;
  SignalScope& operator=(const SignalScope&) = delete;
  const sigset_t& set() const { return set_; }
  const sigset_t& childMask() const { return old_mask_; }

 private:
  sigset_t set_, old_mask_;
  struct sigaction old_chld_ {};
};

std::string minutesSeconds(double s) {
  if (s < 0.0) s = 0.0;
  const long t = static_cast<long>(s + 0.5);
  char b[32];
  if (t >= 3600) {
    std::snprintf(b, sizeof b, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  } else {
    std::snprintf(b, sizeof b, "%ldm%02lds", t / 60, t % 60);
  }
  return b;
}

// Why a finished child does not count as complete, in one line.
std::string failureReason(int status, const fs::path& out_dir, const RunKey& k) {
  const std::string why = eco::cli::describeWaitStatus(status);
  const std::optional<std::string> error = summaryError(out_dir, k);
  std::string detail;
  if (error) {
    detail = *error;
    if (detail.empty() && eco::cli::exitedCleanly(status)) detail = "summary.json says complete: false";
  } else if (eco::cli::exitedCleanly(status)) {
    detail = summaryPath(out_dir, k).string() + " was not written";
  }
  if (detail.empty()) detail = eco::cli::lastLine(logPath(out_dir, k).string());
  return detail.empty() ? why : why + ": " + detail;
}

}  // namespace

namespace {

// flock(2) on path (created), LOCK_EX or LOCK_SH, not waiting; the descriptor. Throws saying `held` when taken.
int lockFile(const std::string& path, int mode, const std::string& held) {
  // O_CLOEXEC: the children must not keep the lock after the sweep died.
  const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  if (flock(fd, mode | LOCK_NB) != 0) {
    close(fd);
    throw std::runtime_error(path + ": " + held);
  }
  return fd;
}

}  // namespace

FolderLock::FolderLock(const fs::path& out_dir, const std::string& shard) {
  fs::create_directories(out_dir);
  const std::string main = (out_dir / ".sweep.lock").string();
  if (shard.empty()) {
    fds_.push_back(lockFile(main, LOCK_EX, "another sweep is running into this folder (wait for it or stop it)"));
    return;
  }
  fds_.push_back(lockFile(main, LOCK_SH, "a whole sweep is running into this folder (wait for it or stop it)"));
  try {
    fds_.push_back(lockFile((out_dir / (".sweep-shard-" + shard + ".lock")).string(), LOCK_EX,
                            "shard " + shard + " is already running into this folder"));
  } catch (...) {
    close(fds_.front());
    throw;
  }
}

FolderLock::FolderLock(const fs::path& out_dir, const std::string& lock_name, const std::string& holder) {
  fs::create_directories(out_dir);
  fds_.push_back(lockFile((out_dir / lock_name).string(), LOCK_EX,
                          "another " + holder + " is running into this folder (wait for it or stop it)"));
}

FolderLock::~FolderLock() {
  for (int fd : fds_) close(fd);
}

namespace {

// One pool's state: the runs waiting, the children running, and the tally so far.
class Pool {
 public:
  Pool(const PoolOptions& o, std::FILE* progress, PoolOutcome* out) : o_(o), progress_(progress), out_(*out) {}

  void add(const RunKey& k) { pending_.push_back(&k); }

  // Keeps `jobs` children running until every run finished or a stop signal came (PoolOutcome::interrupted_by).
  void run() {
    t0_ = Clock::now();
    while (!pending_.empty() || !running_.empty()) {
      while (!pending_.empty() && static_cast<int>(running_.size()) < o_.jobs) {
        launch(*pending_.front());
        pending_.pop_front();
      }
      siginfo_t info;
      const int sig = sigwaitinfo(&signals_.set(), &info);
      if (sig < 0) {
        if (errno == EINTR) continue;
        throw std::runtime_error(std::string("sigwaitinfo: ") + std::strerror(errno));
      }
      if (sig == SIGCHLD) {
        reapAll();
        continue;
      }
      out_.interrupted_by = sig;
      break;
    }
    if (out_.interrupted_by) stopRunning();
  }

 private:
  void launch(const RunKey& k) {
    const fs::path folder = controllerFolder(o_.out_dir, k);
    fs::create_directories(folder);
    // A leftover incomplete summary must not be read as this attempt's result.
    fs::remove(summaryPath(o_.out_dir, k));
    eco::cli::ChildSpec spec;
    spec.exe = o_.runner_exe;
    spec.argv = childArgv(o_.out_dir, k, o_.extra_args);
    if (o_.run_args) {
      const std::vector<std::string> own = o_.run_args(k);
      spec.argv.insert(spec.argv.end(), own.begin(), own.end());
    }
    spec.log_path = logPath(o_.out_dir, k).string();
    for (const auto& a : spec.argv) spec.log_header += (spec.log_header.empty() ? "# " : " ") + a;
    spec.log_header += "\n";
    spec.env = o_.child_env;
    spec.die_with_parent = true;
    const pid_t pid = eco::cli::startChild(spec, &signals_.childMask());
    running_[pid] = {&k, Clock::now()};
  }

  // Books a finished child and prints its progress line.
  void finish(pid_t pid, int status) {
    const auto it = running_.find(pid);
    if (it == running_.end()) return;  // not ours
    const RunKey& k = *it->second.first;
    const double run_s = std::chrono::duration<double>(Clock::now() - it->second.second).count();
    running_.erase(it);
    const bool ok = eco::cli::exitedCleanly(status) && runState(o_.out_dir, k) == RunState::kComplete;
    std::string line;
    if (ok) {
      ++out_.succeeded;
    } else {
      ++out_.failed;
      const std::string reason = failureReason(status, o_.out_dir, k);
      out_.failures.push_back(describe(k) + ": " + reason + "  (log: " + logPath(o_.out_dir, k).string() + ")");
      line = "  " + reason;
    }
    const int finished = out_.succeeded + out_.failed;
    const int left = static_cast<int>(pending_.size() + running_.size());
    const double elapsed_s = std::chrono::duration<double>(Clock::now() - t0_).count();
    // Throughput so far (it already reflects the parallelism) times what is left.
    const double eta_s = elapsed_s / finished * left;
    std::fprintf(progress_, "sweep [%*d/%d] %-6s %-36s %7.1f s | %d failed, %d running | elapsed %s, ETA %s%s\n",
                 static_cast<int>(std::to_string(out_.total).size()), out_.skipped + finished, out_.total,
                 ok ? "ok" : "FAILED", describe(k).c_str(), run_s, out_.failed, static_cast<int>(running_.size()),
                 minutesSeconds(elapsed_s).c_str(), left ? minutesSeconds(eta_s).c_str() : "0m00s", line.c_str());
    std::fflush(progress_);
  }

  void reapAll() {
    int status = 0;
    pid_t pid;
    while ((pid = waitpid(-1, &status, WNOHANG)) > 0) finish(pid, status);
  }

  // SIGTERM to every child, SIGKILL to those still there after kTermGrace_s; returns when all are reaped.
  void stopRunning() {
    std::fprintf(progress_, "ecodrive sweep: %s: stopping %zu running run%s\n", strsignal(out_.interrupted_by),
                 running_.size(), running_.size() == 1 ? "" : "s");
    for (const auto& [pid, run] : running_) kill(pid, SIGTERM);
    const Clock::time_point deadline = Clock::now() + std::chrono::seconds(kTermGrace_s);
    bool killed = false;
    while (!running_.empty()) {
      int status = 0;
      pid_t pid;
      while ((pid = waitpid(-1, &status, WNOHANG)) > 0) running_.erase(pid);
      if (running_.empty()) break;
      if (!killed && Clock::now() > deadline) {
        for (const auto& [p, run] : running_) kill(p, SIGKILL);
        killed = true;
      }
      timespec tick{0, 200 * 1000 * 1000};
      sigtimedwait(&signals_.set(), nullptr, &tick);
    }
  }

  const PoolOptions& o_;
  std::FILE* progress_;
  PoolOutcome& out_;
  SignalScope signals_;
  std::deque<const RunKey*> pending_;
  std::map<pid_t, std::pair<const RunKey*, Clock::time_point>> running_;
  Clock::time_point t0_;
};

}  // namespace

PoolOutcome runPool(const std::vector<RunKey>& runs, const PoolOptions& o, std::FILE* progress) {
  PoolOutcome out;
  out.total = static_cast<int>(runs.size());
  std::vector<const RunKey*> pending;
  for (const auto& k : runs) {
    if (runState(o.out_dir, k) == RunState::kComplete) {
      ++out.skipped;
    } else {
      pending.push_back(&k);
    }
  }
  std::fprintf(progress, "ecodrive sweep: %d runs, %d complete already, %zu to run on %d worker%s -> %s\n", out.total,
               out.skipped, pending.size(), o.jobs, o.jobs == 1 ? "" : "s", o.out_dir.string().c_str());
  std::fflush(progress);
  if (pending.empty()) return out;
  Pool pool(o, progress, &out);  // blocks the pool's signals until it is done
  for (const RunKey* k : pending) pool.add(*k);
  pool.run();
  return out;
}

}  // namespace eco::sweep
