// Escaping text for XML and HTML attributes and content: one definition for the MJCF and URDF
// writers and the viewer's pages.
#pragma once

#include <string>

namespace adam {

/// `s` with & < > " ' replaced by their entities.
inline std::string xml_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace adam
