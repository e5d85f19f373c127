// call_isolated: fork, run, poll waitpid until the child ends or the deadline passes.
#include "isolated_call.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

namespace labanseg {
namespace {

// The child's exit codes for a call that returned (anything else is a crash, e.g. a sanitizer's
// report exits with 1).
constexpr int kExitTrue = 0;
constexpr int kExitFalse = 3;
constexpr int kExitThrew = 4;  // the call threw: false, with what() as the message

[[noreturn]] void run_child(const std::function<bool(std::string&)>& call, int message_fd) {
  for (const int s : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL, SIGTRAP}) std::signal(s, SIG_DFL);
  const rlimit no_core{0, 0};
  setrlimit(RLIMIT_CORE, &no_core);  // a crash here is an answer, not a core file in the cwd
  int code = kExitThrew;
  std::string message;
  try {
    code = call(message) ? kExitTrue : kExitFalse;
  } catch (const std::exception& e) {
    message = e.what();
  } catch (...) {
    message = "unknown exception";
  }
  message.resize(std::min(message.size(), kIsolatedMessageBytes));
  for (std::size_t done = 0; done < message.size();) {
    const ssize_t n = write(message_fd, message.data() + done, message.size() - done);
    if (n <= 0 && errno != EINTR) break;
    if (n > 0) done += static_cast<std::size_t>(n);
  }
  _exit(code);
}

void sleep_us(long microseconds) {
  timespec t{0, microseconds * 1000};
  nanosleep(&t, nullptr);  // an interrupting signal only shortens one poll
}

std::string signal_text(int signal) {
  const char* name = strsignal(signal);
  return "signal " + std::to_string(signal) + (name ? std::string(", ") + name : "");
}

// The message the child wrote, read once it has ended (all of it sits in the pipe's buffer).
std::string read_message(int fd) {
  std::string message;
  char buffer[512];
  for (;;) {
    const ssize_t n = read(fd, buffer, sizeof buffer);
    if (n > 0) {
      message.append(buffer, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  return message.substr(0, kIsolatedMessageBytes);
}

}  // namespace

IsolatedOutcome call_isolated(const std::function<bool(std::string& message)>& call,
                              double deadline_s) {
  using Clock = std::chrono::steady_clock;
  IsolatedOutcome out;
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) {  // not inherited by a program another thread starts
    out.kind = IsolatedOutcome::Kind::kNoChild;
    out.detail = std::string("pipe: ") + std::strerror(errno);
    return out;
  }
  const Clock::time_point start = Clock::now();
  const pid_t pid = fork();
  if (pid < 0) {
    out.kind = IsolatedOutcome::Kind::kNoChild;
    out.detail = std::string("fork: ") + std::strerror(errno);
    close(fds[0]);
    close(fds[1]);
    return out;
  }
  if (pid == 0) {
    close(fds[0]);
    run_child(call, fds[1]);
  }
  close(fds[1]);
  struct CloseOnReturn {
    int fd;
    ~CloseOnReturn() { close(fd); }
  } const reader{fds[0]};

  const Clock::time_point deadline =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(deadline_s));
  int status = 0;
  long poll_us = 50;  // doubles to 2 ms: a quick call costs little waiting, a slow one few polls
  for (;;) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0 && errno != EINTR) {  // someone else reaped it (a SIGCHLD handler set to ignore)
      out.kind = IsolatedOutcome::Kind::kNoChild;
      out.detail = std::string("waitpid: ") + std::strerror(errno);
      return out;
    }
    if (Clock::now() >= deadline) {
      kill(pid, SIGKILL);
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      out.kind = IsolatedOutcome::Kind::kTimedOut;
      out.seconds = std::chrono::duration<double>(Clock::now() - start).count();
      char text[64];
      std::snprintf(text, sizeof text, "still running after %.1f s", deadline_s);
      out.detail = text;
      return out;
    }
    sleep_us(poll_us);
    poll_us = std::min(poll_us * 2, 2000L);
  }
  out.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (WIFSIGNALED(status)) {
    out.kind = IsolatedOutcome::Kind::kCrashed;
    out.signal = WTERMSIG(status);
    out.detail = signal_text(out.signal);
  } else if (WIFEXITED(status) && (WEXITSTATUS(status) == kExitTrue ||
                                   WEXITSTATUS(status) == kExitFalse ||
                                   WEXITSTATUS(status) == kExitThrew)) {
    out.kind = IsolatedOutcome::Kind::kFinished;
    out.value = WEXITSTATUS(status) == kExitTrue;
    out.message = read_message(reader.fd);
  } else {
    out.kind = IsolatedOutcome::Kind::kCrashed;
    out.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    out.detail = "exit code " + std::to_string(out.exit_code);
  }
  return out;
}

}  // namespace labanseg
