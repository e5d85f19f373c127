// Checking the one-line errors of the authoring library: `action` must throw an InputError whose
// message contains `expected` and is a single line.
#pragma once

#include <doctest/doctest.h>

#include <functional>
#include <string>

#include "labanseg/authoring/io/input_error.h"

namespace labanseg::test {

inline void expect_input_error(const std::function<void()>& action, const std::string& expected) {
  try {
    action();
    FAIL("expected an InputError containing: " << expected);
  } catch (const InputError& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find(expected) != std::string::npos);
    CHECK(what.find('\n') == std::string::npos);
  }
}

}  // namespace labanseg::test
