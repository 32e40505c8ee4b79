// Helpers for the adam_core tests.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "adam/script.hpp"

namespace adam::test {

/// The "line:column: message" of the ParseError that parsing + expanding `text` throws,
/// or "no error".
inline std::string error_of(const std::string& text) {
  try {
    parse_robot(text, "t.adam");
  } catch (const ParseError& e) {
    std::string w = e.what();
    const std::string prefix = "t.adam:";
    return w.rfind(prefix, 0) == 0 ? w.substr(prefix.size()) : w;
  }
  return "no error";
}

/// write_robot(r) parses back to r (ASSERT: the test stops at the first robot that does not),
/// and both writers are a fixed point on it: write_robot again, and fmt (write_script).
inline void expect_round_trip(const RobotSpec& r) {
  const std::string text = write_robot(r);
  const RobotSpec back = parse_robot(text);
  ASSERT_EQ(back, r) << text;
  EXPECT_EQ(write_robot(back), text);
  EXPECT_EQ(write_script(parse_script(text)), text);
}

}  // namespace adam::test
