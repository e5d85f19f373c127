// A call run in a forked child process under a deadline, so that a crash or a hang inside a
// third-party parser (Debian's Assimp 5.2 is not hardened against malformed FBX files:
// tests/fuzz/fuzz_fbx.cpp found a stack overflow, a failed assertion and a hang) costs the
// child, not the editor or the command that asked. Private to the io concern (fbx_scene.cpp).
//
// The child shares back how it ended, a yes/no and a short message (the parser's error): the
// caller repeats only a call that succeeded in its own process, which is exact for a
// deterministic call (the same bytes through the same library) and costs it twice, while a
// call that fails fails in the child alone (with whatever it leaks there).
//
// POSIX only (fork, waitpid). Where a child cannot be made (fork fails: out of processes or
// memory), the outcome says so and the caller decides; it is never silently skipped.
#pragma once

#include <functional>
#include <string>

namespace labanseg {

struct IsolatedOutcome {
  enum class Kind {
    kFinished,   // the call ended in the child; `value` is what it returned (false if it threw,
                 // with what() as the message)
    kCrashed,    // the child died: `signal` > 0 killed it, or it exited with `exit_code`
    kTimedOut,   // the child ran past the deadline and was killed
    kNoChild,    // no child could be forked (errno text in `detail`)
  };
  Kind kind = Kind::kNoChild;
  bool value = false;
  std::string message;   // what the call wrote to its `message` (at most kIsolatedMessageBytes)
  int signal = 0;
  int exit_code = 0;
  double seconds = 0.0;  // wall time the child ran, seconds
  std::string detail;    // "signal 11, Segmentation fault", "exit code 1", "fork: ..."
};

constexpr std::size_t kIsolatedMessageBytes = 4096;  // fits a pipe's buffer: the child never blocks

// Runs `call` in a forked child and waits at most `deadline_s` seconds (wall time) for it. In
// the child the crash signals (SEGV, BUS, ABRT, FPE, ILL, TRAP) take their default action, so
// a sanitizer's or fuzzer's handler inherited from the parent does not report the child's crash
// as the parent's, and writes no core file; the child leaves with _exit (no atexit handlers, no
// leak check).
IsolatedOutcome call_isolated(const std::function<bool(std::string& message)>& call,
                              double deadline_s);

}  // namespace labanseg
