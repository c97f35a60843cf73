#pragma once
// Checks of the scene parser's messages, `x.yaml: <path>: expected <expected>, got <got>`, shared
// by the io tests.

#include <gtest/gtest.h>

#include <string>

namespace tandem::test {

/// `message` starts with `x.yaml: <path>: expected <expected>`, and its part from ", got " on
/// contains `got`.
inline void expect_refusal(const std::string& message, const std::string& path, const std::string& expected,
                           const std::string& got) {
  const std::string head = "x.yaml: " + path + ": expected " + expected;
  EXPECT_EQ(message.rfind(head, 0), 0u) << "message: " << message << "\nwanted prefix: " << head;
  const size_t got_at = message.find(", got ");
  ASSERT_NE(got_at, std::string::npos) << message;
  EXPECT_NE(message.find(got, got_at), std::string::npos) << "message: " << message << "\nwanted got: " << got;
}

/// `message` is `x.yaml: <path>: expected ...<expected>..., got ...<got>...`.
inline void expect_message(const std::string& message, const std::string& path, const std::string& expected,
                           const std::string& got) {
  const std::string head = "x.yaml: " + path + ": expected ";
  EXPECT_EQ(message.rfind(head, 0), 0u) << "message: " << message << "\nwanted prefix: " << head;
  const size_t got_at = message.find(", got ");
  ASSERT_NE(got_at, std::string::npos) << message;
  EXPECT_NE(message.substr(0, got_at).find(expected), std::string::npos) << message << "\nwanted: " << expected;
  EXPECT_NE(message.substr(got_at).find(got), std::string::npos) << message << "\nwanted got: " << got;
}

}  // namespace tandem::test
