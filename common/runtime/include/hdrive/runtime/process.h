#pragma once
// Starting other programs: the one fork/exec of hdrive (the launcher's services and RouDi, the
// demo's and the log tool's plotting, openssl for DDS Security). Never in a loop.

#include <sys/types.h>

#include <functional>
#include <string>
#include <vector>

namespace hdrive::runtime {

struct SpawnOptions {
  bool capture = false;            ///< the child's stdout and stderr into a pipe (Spawned::out_fd)
  bool own_process_group = false;  ///< setpgid(0, 0): a Ctrl-C at the terminal reaches the parent only
  std::vector<std::string> env;    ///< "NAME=value" added to the child's environment
  /// Runs in the child after fork, before exec (scheduling policy, CPU affinity).
  std::function<void()> in_child;
};

struct Spawned {
  pid_t pid = -1;
  int out_fd = -1;  ///< read end of the output pipe (capture), else -1; close-on-exec
};

/// Starts argv[0] (searched on PATH when it has no '/') with `options`. A program that cannot be
/// executed exits 127 after printing why. Throws std::runtime_error when pipe or fork fail.
Spawned spawn(const std::vector<std::string>& argv, const SpawnOptions& options = {});

/// How a child ended, from waitpid's status.
struct ExitStatus {
  bool exited = false;  ///< ended by exit: code is valid
  int code = -1;
  int signal = 0;       ///< killed by this signal
  [[nodiscard]] bool success() const { return exited && code == 0; }
};
[[nodiscard]] ExitStatus exit_status(int waitpid_status);
/// "exit code 3", "killed by signal Killed".
[[nodiscard]] std::string describe(const ExitStatus& s);

/// Waits for `pid` (retrying on EINTR). Throws std::runtime_error if waitpid fails.
ExitStatus wait_for(pid_t pid);

/// Runs argv to its end; with `output` its stdout and stderr are collected there, otherwise they
/// go where this process's go. Throws std::runtime_error when it cannot be started.
ExitStatus run(const std::vector<std::string>& argv, std::string* output = nullptr);

}  // namespace hdrive::runtime
