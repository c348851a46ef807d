// Checking that a call throws tessera::Error with the right code and a
// message that names the problem.
#pragma once

#include <initializer_list>
#include <string>

#include <gtest/gtest.h>

#include <tessera/core/error.hpp>

namespace tessera::test {

// Expects `fn` to throw tessera::Error with `code` and a message containing every one of `parts`.
template <class Fn> void expectError(Fn&& fn, ErrorCode code, std::initializer_list<std::string> parts) {
  try {
    fn();
    ADD_FAILURE() << "no tessera::Error thrown; expected one naming '"
                  << (parts.size() ? *parts.begin() : std::string()) << "'";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    for (const std::string& part : parts)
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}
template <class Fn> void expectError(Fn&& fn, ErrorCode code, const std::string& part) {
  expectError(std::forward<Fn>(fn), code, {part});
}

}  // namespace tessera::test
