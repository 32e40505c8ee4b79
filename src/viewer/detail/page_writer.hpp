// Assembling a page: the embedded template, style and script, and the page's JSON data.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace adam::detail {

/// The HTML page: `title` (escaped) and `data` (a JSON object with a "page" member) in the
/// embedded template, with the embedded style and script.
std::string render_page(const std::string& title, const nlohmann::json& data);

/// `v` rounded to `digits` decimals (so that the JSON text stays short); NaN and
/// infinities become null in JSON, which the page reads as a gap.
nlohmann::json rounded(double v, int digits);

/// Writes `text` to `path` through a temporary file in the same folder and a rename.
/// Throws std::runtime_error when it cannot.
void write_text_atomically(const std::string& path, const std::string& text);

}  // namespace adam::detail
