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

}  // namespace adam::test
