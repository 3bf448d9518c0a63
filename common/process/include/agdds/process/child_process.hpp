#pragma once
// A child process that is always reaped: the destructor sends SIGTERM, waits, then SIGKILL.
// The child runs in its own process group and signals go to the whole group.

#include <sys/types.h>

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace agdds::process {

struct ChildSpec {
  std::string executable;                       ///< path; not searched in PATH unless no '/'
  std::vector<std::string> args;                ///< without argv[0]
  std::map<std::string, std::string> env;       ///< added to (or overriding) the parent's env
  std::string log_file;                         ///< stdout+stderr go here; empty: inherit
  /// SIGTERM the child when the parent dies, even by SIGKILL (its own process group keeps it out
  /// of the parent's group otherwise, so it would run on as an orphan). Linux sends it when the
  /// *thread* that started the child exits: start such children from a thread that lives as long
  /// as the process (the main thread).
  bool die_with_parent = false;
};

class ChildProcess {
 public:
  /// Starts the child. Throws std::runtime_error when fork/exec fails (exec failure is detected
  /// through a close-on-exec pipe, so a wrong path is reported here, not as a silent exit).
  explicit ChildProcess(const ChildSpec& spec);
  ~ChildProcess();  ///< stop(5 s) if still running
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  /// True while the child has not exited (reaps it if it has).
  bool running();
  /// Sends a signal (no-op once reaped).
  void signal(int sig);
  /// Waits for exit up to `timeout`; returns the exit status if it exited.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  /// SIGTERM, wait up to `grace`, then SIGKILL. Returns the wait status as decoded by exit_code().
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(5000));
  /// Exit code if it exited normally, 128 + signal if killed, -1 while running.
  int exit_code() const { return exit_code_; }
  const std::string& log_file() const { return log_file_; }
  /// The tail of the log file (for test failure messages).
  std::string log_tail(size_t max_bytes = 4000) const;

 private:
  void record_status(int status);
  pid_t pid_ = -1;
  bool reaped_ = false;
  int exit_code_ = -1;
  std::string log_file_;
};

/// True while process `pid` (any process, not only a child of ours) exists and is not a zombie:
/// a zombie waits for a parent to reap it (an orphan's new parent, pid 1 of a container, may reap
/// late or never), but it runs no more code.
bool process_running(pid_t pid);

}  // namespace agdds::process
