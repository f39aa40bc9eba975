// The one fork/exec (process.h).

#include "hdrive/runtime/process.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace hdrive::runtime {

namespace {
[[noreturn]] void fail(const std::string& what) { throw std::runtime_error(what + ": " + std::strerror(errno)); }
}  // namespace

Spawned spawn(const std::vector<std::string>& argv, const SpawnOptions& options) {
  if (argv.empty()) throw std::runtime_error("spawn: no program");
  int fds[2] = {-1, -1};
  if (options.capture && pipe2(fds, O_CLOEXEC) != 0) fail("pipe");
  const pid_t pid = fork();
  if (pid < 0) {
    if (options.capture) {
      close(fds[0]);
      close(fds[1]);
    }
    fail("fork");
  }
  if (pid == 0) {
    if (options.capture) {
      dup2(fds[1], STDOUT_FILENO);  // dup2 clears close-on-exec on the copies
      dup2(fds[1], STDERR_FILENO);
    }
    if (options.own_process_group) setpgid(0, 0);
    if (options.in_child) options.in_child();
    for (const auto& e : options.env) putenv(const_cast<char*>(e.c_str()));  // the child's copy
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    std::fprintf(stderr, "cannot run %s: %s\n", args[0], std::strerror(errno));
    _exit(127);
  }
  Spawned s{pid, -1};
  if (options.capture) {
    close(fds[1]);
    s.out_fd = fds[0];
  }
  return s;
}

ExitStatus exit_status(int status) {
  ExitStatus e;
  if (WIFEXITED(status)) {
    e.exited = true;
    e.code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    e.signal = WTERMSIG(status);
  }
  return e;
}

std::string describe(const ExitStatus& s) {
  if (s.exited) return "exit code " + std::to_string(s.code);
  if (s.signal != 0) return std::string("killed by signal ") + strsignal(s.signal);
  return "stopped";
}

ExitStatus wait_for(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) fail("waitpid");
  }
  return exit_status(status);
}

ExitStatus run(const std::vector<std::string>& argv, std::string* output) {
  SpawnOptions options;
  options.capture = output != nullptr;
  const Spawned s = spawn(argv, options);
  if (output != nullptr) {
    output->clear();
    char buf[4096];
    for (;;) {
      const ssize_t n = read(s.out_fd, buf, sizeof buf);
      if (n > 0) output->append(buf, static_cast<std::size_t>(n));
      else if (n == 0 || errno != EINTR) break;
    }
    close(s.out_fd);
  }
  return wait_for(s.pid);
}

}  // namespace hdrive::runtime
