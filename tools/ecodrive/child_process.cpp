#include "child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

extern char** environ;

namespace eco::cli {

namespace {

// The child's environment: ours with spec.env set on top. Built before fork (setenv is not
// async-signal-safe, the child may only exec).
std::vector<std::string> childEnvironment(const ChildSpec& spec) {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    const std::string entry(*e);
    const std::string name = entry.substr(0, entry.find('='));
    bool replaced = false;
    for (const auto& [k, v] : spec.env) replaced = replaced || k == name;
    if (!replaced) env.push_back(entry);
  }
  for (const auto& [k, v] : spec.env) env.push_back(k + "=" + v);
  return env;
}

std::vector<char*> pointers(std::vector<std::string>& strings) {
  std::vector<char*> p;
  for (auto& s : strings) p.push_back(s.data());
  p.push_back(nullptr);
  return p;
}

// Only async-signal-safe calls between fork and execve (no strerror, no allocation): the message names
// errno by number.
[[noreturn]] void childWrite(const char* what, const char* exe) {
  char num[16];
  int n = errno, len = 0;
  char digits[16];
  do {
    digits[len++] = static_cast<char>('0' + n % 10);
    n /= 10;
  } while (n > 0 && len < 15);
  for (int i = 0; i < len; ++i) num[i] = digits[len - 1 - i];
  num[len] = '\0';
  const char* parts[] = {"ecodrive: ", what, " ", exe, ": errno ", num, "\n"};
  for (const char* p : parts) {
    if (write(STDERR_FILENO, p, strlen(p)) < 0) break;
  }
  _exit(127);
}

}  // namespace

pid_t startChild(const ChildSpec& spec, const void* child_sigmask) {
  std::vector<std::string> args = spec.argv;
  std::vector<std::string> env = childEnvironment(spec);
  std::vector<char*> argv_p = pointers(args);
  std::vector<char*> env_p = pointers(env);
  int log_fd = -1;
  if (!spec.log_path.empty()) {
    log_fd = open(spec.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
    if (log_fd < 0) throw std::runtime_error(spec.log_path + ": cannot open the log: " + std::strerror(errno));
    if (!spec.log_header.empty() &&
        write(log_fd, spec.log_header.data(), spec.log_header.size()) != static_cast<ssize_t>(spec.log_header.size())) {
      const int err = errno;
      close(log_fd);
      throw std::runtime_error(spec.log_path + ": cannot write the log: " + std::strerror(err));
    }
  }
  int null_fd = -1;
  if (spec.null_stdin) {
    null_fd = open("/dev/null", O_RDONLY | O_CLOEXEC);
    if (null_fd < 0) {
      if (log_fd >= 0) close(log_fd);
      throw std::runtime_error(std::string("/dev/null: cannot open: ") + std::strerror(errno));
    }
  }
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    const int err = errno;
    if (log_fd >= 0) close(log_fd);
    if (null_fd >= 0) close(null_fd);
    throw std::runtime_error(std::string("fork for ") + spec.exe + ": " + std::strerror(err));
  }
  if (pid == 0) {
    if (spec.die_with_parent) {
      if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0) childWrite("prctl(PR_SET_PDEATHSIG) before", spec.exe.c_str());
      // The parent may have died between fork and prctl: then nobody would deliver the signal.
      if (getppid() != parent) _exit(143);
    }
    if (child_sigmask) sigprocmask(SIG_SETMASK, static_cast<const sigset_t*>(child_sigmask), nullptr);
    if (log_fd >= 0 && (dup2(log_fd, STDOUT_FILENO) < 0 || dup2(log_fd, STDERR_FILENO) < 0)) {
      childWrite("dup2 of the log for", spec.exe.c_str());
    }
    if (null_fd >= 0 && dup2(null_fd, STDIN_FILENO) < 0) childWrite("dup2 of /dev/null for", spec.exe.c_str());
    execve(spec.exe.c_str(), argv_p.data(), env_p.data());
    childWrite("cannot execute", spec.exe.c_str());
  }
  if (log_fd >= 0) close(log_fd);
  if (null_fd >= 0) close(null_fd);
  return pid;
}

int waitChild(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  }
  return status;
}

std::string describeWaitStatus(int status) {
  if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = strsignal(sig);
    return "killed by signal " + std::to_string(sig) + (name ? std::string(" (") + name + ")" : std::string());
  }
  return "wait status " + std::to_string(status);
}

bool exitedCleanly(int status) { return WIFEXITED(status) && WEXITSTATUS(status) == 0; }

std::string lastLine(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return "";
  f.seekg(0, std::ios::end);
  const std::streamoff size = f.tellg();
  const std::streamoff from = size > 4096 ? size - 4096 : 0;
  f.seekg(from);
  std::string tail(static_cast<std::size_t>(size - from), '\0');
  f.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  std::size_t end = tail.find_last_not_of(" \t\r\n");
  if (end == std::string::npos) return "";
  const std::size_t begin = tail.rfind('\n', end);
  return tail.substr(begin == std::string::npos ? 0 : begin + 1,
                     end - (begin == std::string::npos ? 0 : begin + 1) + 1);
}

}  // namespace eco::cli
