#pragma once
// A child process for system tests: argv and extra environment in, combined stdout/stderr
// collected on a thread, signals, and a bounded wait for exit. Killed on destruction.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace harc::test {

class ChildProcess {
 public:
  ChildProcess(const std::vector<std::string>& argv, const std::vector<std::string>& env = {}) {
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      dup2(fds[1], 1);
      dup2(fds[1], 2);
      close(fds[0]);
      close(fds[1]);
      setpgid(0, 0);
      for (const auto& e : env) putenv(const_cast<char*>(e.c_str()));
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      execvp(args[0], args.data());
      _exit(127);
    }
    close(fds[1]);
    fd_ = fds[0];
    reader_ = std::thread([this] { read_loop(); });
  }
  ~ChildProcess() {
    if (!exit_code_) {
      // A clean stop first, so that DDS participants say goodbye and free their shared
      // memory; SIGKILL only for a process that does not stop.
      kill(pid_, SIGINT);
      if (!wait_exit(std::chrono::seconds(3))) {
        kill(-pid_, SIGKILL);
        wait_exit(std::chrono::seconds(5));
      }
    }
    if (reader_.joinable()) reader_.join();
    close(fd_);
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  void signal(int sig) { kill(pid_, sig); }

  /// The exit status (128 + signal when killed by a signal), or nullopt on timeout.
  std::optional<int> wait_exit(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!exit_code_) {
      int status = 0;
      const pid_t r = waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        // The exit can be seen before the reader has drained the pipe: wait (bounded: a
        // grandchild may hold the pipe open) for its end, so output() has the last lines.
        const auto drain_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
        while (!eof_ && std::chrono::steady_clock::now() < drain_deadline)
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
        break;
      }
      if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return exit_code_;
  }

  std::string output() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return output_;
  }
  /// Waits until the output contains `text`.
  bool wait_for_output(const std::string& text, std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      if (output().find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return output().find(text) != std::string::npos;
  }

 private:
  void read_loop() {
    char buf[4096];
    for (;;) {
      const ssize_t n = read(fd_, buf, sizeof(buf));
      if (n <= 0) {
        eof_ = true;
        return;
      }
      std::lock_guard<std::mutex> lock(mutex_);
      output_.append(buf, static_cast<size_t>(n));
    }
  }

  pid_t pid_ = -1;
  int fd_ = -1;
  std::thread reader_;
  mutable std::mutex mutex_;
  std::string output_;
  std::optional<int> exit_code_;
  std::atomic<bool> eof_{false};
};

}  // namespace harc::test
