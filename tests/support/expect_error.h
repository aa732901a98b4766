// Checks that a call throws a flatcut::Error with the expected code and a message that names the place.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "core/errors.h"

namespace flatcut::testing {

// Returns the error's message so that tests can check more of it.
inline std::string expect_error(const std::function<void()>& call, const std::string& code,
                                const std::string& message_part) {
  try {
    call();
  } catch (const Error& error) {
    EXPECT_EQ(to_string(error.code()), code) << error.what();
    EXPECT_NE(std::string(error.what()).find(message_part), std::string::npos)
        << "message: " << error.what() << "\nexpected to contain: " << message_part;
    return error.what();
  }
  ADD_FAILURE() << "expected a flatcut::Error with code " << code;
  return {};
}

}  // namespace flatcut::testing
