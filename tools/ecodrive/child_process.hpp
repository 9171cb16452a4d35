#pragma once
// Child processes for `ecodrive sweep` and `ecodrive plot` (Linux/POSIX: fork + execve).
//
// fork + execve rather than std::system: no shell between us and the child (arguments are passed as they
// are, no quoting), the child's stdout and stderr go straight into a log file, and the child can be tied
// to our lifetime (PR_SET_PDEATHSIG), which posix_spawn cannot do.
#include <sys/types.h>

#include <string>
#include <utility>
#include <vector>

namespace eco::cli {

struct ChildSpec {
  std::string exe;                // path passed to execve (no PATH search), e.g. /proc/self/exe
  std::vector<std::string> argv;  // argv[0] included
  std::string log_path;           // stdout and stderr go here (truncated first); "" = inherit ours
  std::string log_header;         // written to the log before the child starts (the command, say)
  bool null_stdin = true;         // stdin from /dev/null: workers must not compete for the terminal
  std::vector<std::pair<std::string, std::string>> env;  // set (or replace) in the child's environment
  // Deliver SIGTERM to the child when we die, however we die (SIGKILL included): a killed sweep must not
  // leave runs writing into folders that its restart is about to run again.
  bool die_with_parent = false;
};

// Starts the child; returns its pid. Throws std::runtime_error naming the log file or fork's error. An exec
// failure shows in the child: it writes "cannot execute EXE: reason" to its stderr and exits with 127.
// The caller's signal mask is restored to `child_sigmask` in the child when given (the sweep blocks
// SIGCHLD/SIGINT/SIGTERM for itself, its children must not inherit that).
pid_t startChild(const ChildSpec& spec, const void* child_sigmask = nullptr);

// Waits for this child (retrying on EINTR); returns the raw wait status.
int waitChild(pid_t pid);

// "exit 3", "killed by signal 9 (Killed)".
std::string describeWaitStatus(int status);
// True when the child exited normally with code 0.
bool exitedCleanly(int status);

// The last non-empty line of a text file (reads at most the last 4 KiB); "" when none or unreadable.
std::string lastLine(const std::string& path);

}  // namespace eco::cli
