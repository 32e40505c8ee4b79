// The enums that files and command lines spell as words (engine, integrator, trial statistic,
// controller, archive, invalid policy): one table of names per enum, so that its to_string and
// its parse agree, and one refusal's wording for all ("engine: expected ode or mujoco, got 'x'").
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace adam {

template <class E>
struct EnumName {
  E value;
  const char* name;
};

/// The name of `value` in `names`; "?" for a value the table does not have.
template <class E, std::size_t N>
const char* enum_name(E value, const EnumName<E> (&names)[N]) {
  for (const EnumName<E>& n : names)
    if (n.value == value) return n.name;
  return "?";
}

/// The value named `text` in `names`; throws std::invalid_argument "WHAT: expected a, b or c,
/// got 'TEXT'" (the names in the table's order) for any other text.
template <class E, std::size_t N>
E parse_enum_name(const std::string& text, const EnumName<E> (&names)[N], const char* what) {
  std::string expected;
  for (std::size_t i = 0; i < N; ++i) {
    if (text == names[i].name) return names[i].value;
    expected += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::string(names[i].name);
  }
  throw std::invalid_argument(std::string(what) + ": expected " + expected + ", got '" + text + "'");
}

}  // namespace adam
