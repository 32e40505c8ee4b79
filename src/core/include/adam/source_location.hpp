// Source locations and the errors that carry them.
#pragma once

#include <stdexcept>
#include <string>

namespace adam {

/// A place in a script: 1-based line and column (columns count characters, not bytes).
struct SourceLocation {
  std::string file;  ///< file name as given by the user ("<input>" for strings)
  int line = 0;      ///< 0 when unknown
  int column = 0;

  bool known() const { return line > 0; }
  /// "file:line:column" (or just "file" when the position is unknown).
  std::string str() const;
};

/// An error in user input that has a place: what() reads "file:line:column: message".
class LocatedError : public std::runtime_error {
 public:
  LocatedError(SourceLocation loc, const std::string& message);
  const SourceLocation& location() const { return m_loc; }
  /// The message without the location prefix.
  const std::string& message() const { return m_message; }

 private:
  SourceLocation m_loc;
  std::string m_message;
};

/// A syntax error or a semantic error of the script (unknown name, value out of range,
/// face used twice, limits exceeded). The command line maps it to exit code 2.
class ParseError : public LocatedError {
 public:
  using LocatedError::LocatedError;
};

/// A robot that is well formed but cannot be built (intersecting modules). Exit code 1.
class ValidationError : public LocatedError {
 public:
  using LocatedError::LocatedError;
};

}  // namespace adam
