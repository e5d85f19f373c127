// call_isolated (the io concern's private isolated_call.h): how a call ran in a forked child
// ended, and that the parent survives what kills the child. The FBX reader uses it to keep
// Assimp's crashes and hangs out of the editor (fbx_loader_test.cpp covers that end).
#include "isolated_call.h"

#include <doctest/doctest.h>

#include <csignal>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <unistd.h>

using namespace labanseg;
using Kind = IsolatedOutcome::Kind;

TEST_CASE("isolated call: a call that returns gives its value") {
  const IsolatedOutcome yes = call_isolated([](std::string&) { return true; }, 10.0);
  CHECK(yes.kind == Kind::kFinished);
  CHECK(yes.value);
  CHECK(yes.message.empty());
  const IsolatedOutcome no = call_isolated([](std::string&) { return false; }, 10.0);
  CHECK(no.kind == Kind::kFinished);
  CHECK_FALSE(no.value);
  CHECK(no.seconds < 10.0);
}

TEST_CASE("isolated call: the child's message comes back, cut at kIsolatedMessageBytes") {
  const IsolatedOutcome refused = call_isolated(
      [](std::string& message) {
        message = "Unexpected end of file at line 12";
        return false;
      },
      10.0);
  CHECK(refused.kind == Kind::kFinished);
  CHECK_FALSE(refused.value);
  CHECK(refused.message == "Unexpected end of file at line 12");

  const IsolatedOutcome long_one = call_isolated(
      [](std::string& message) {
        message.assign(3 * kIsolatedMessageBytes, 'x');
        return true;
      },
      10.0);
  CHECK(long_one.value);
  CHECK(long_one.message == std::string(kIsolatedMessageBytes, 'x'));
}

TEST_CASE("isolated call: a call that throws ends as false with what() as the message") {
  const IsolatedOutcome out =
      call_isolated([](std::string&) -> bool { throw std::runtime_error("bad file"); }, 10.0);
  CHECK(out.kind == Kind::kFinished);
  CHECK_FALSE(out.value);
  CHECK(out.message == "bad file");
}

TEST_CASE("isolated call: the child's crash is reported with its signal; the parent goes on") {
  const IsolatedOutcome segv = call_isolated(
      [](std::string&) {
        std::raise(SIGSEGV);
        return true;
      },
      10.0);
  CHECK(segv.kind == Kind::kCrashed);
  CHECK(segv.signal == SIGSEGV);
  CHECK(segv.detail.find("signal " + std::to_string(SIGSEGV)) == 0);

  const IsolatedOutcome abort = call_isolated(
      [](std::string&) {
        std::abort();
        return true;
      },
      10.0);
  CHECK(abort.kind == Kind::kCrashed);
  CHECK(abort.signal == SIGABRT);

  // A sanitizer's report ends the process with exit code 1: a crash too, not a value.
  const IsolatedOutcome report = call_isolated(
      [](std::string&) {
        _exit(1);
        return true;
      },
      10.0);
  CHECK(report.kind == Kind::kCrashed);
  CHECK(report.signal == 0);
  CHECK(report.exit_code == 1);
  CHECK(report.detail == "exit code 1");
}

TEST_CASE("isolated call: a hang is killed at the deadline") {
  const IsolatedOutcome out = call_isolated(
      [](std::string&) {
        for (;;) pause();  // waits for a signal that never comes; SIGKILL ends it
        return true;
      },
      0.3);
  CHECK(out.kind == Kind::kTimedOut);
  CHECK(out.seconds >= 0.3);
  CHECK(out.seconds < 5.0);
  CHECK(out.detail == "still running after 0.3 s");
}

TEST_CASE("isolated call: the child changes nothing in the parent") {
  int touched = 0;
  const IsolatedOutcome out = call_isolated(
      [&touched](std::string&) {
        touched = 1;
        return touched == 1;
      },
      10.0);
  CHECK(out.kind == Kind::kFinished);
  CHECK(out.value);       // the child saw its own write
  CHECK(touched == 0);    // the parent did not
}
