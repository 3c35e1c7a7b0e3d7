// Test helper: a call that must be refused with std::invalid_argument, and a message that names
// what was wrong.
#pragma once

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace longjump::testing_support {

/// Runs `f`, which must throw std::invalid_argument whose message contains `needle`.
template <class F>
void expect_invalid(F&& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning \"" << needle << "\"";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << "message \"" << e.what() << "\" does not mention \"" << needle << "\"";
  }
}

}  // namespace longjump::testing_support
