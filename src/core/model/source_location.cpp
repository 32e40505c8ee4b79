#include "adam/source_location.hpp"

namespace adam {

std::string SourceLocation::str() const {
  if (!known()) return file;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

static std::string prefixed(const SourceLocation& loc, const std::string& message) {
  const std::string where = loc.str();
  return where.empty() ? message : where + ": " + message;
}

LocatedError::LocatedError(SourceLocation loc, const std::string& message)
    : std::runtime_error(prefixed(loc, message)), m_loc(std::move(loc)), m_message(message) {}

}  // namespace adam
