#include "detail/page_writer.hpp"

#include "adam/xml_escape.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "detail/web_assets.hpp"

namespace adam::detail {
namespace {


/// JSON text that is safe inside <script>: "</" cannot close the element ("<\/" is the same
/// string in JSON), and "<!--" cannot open a comment.
std::string script_safe_json(const nlohmann::json& data) {
  const std::string text = data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '<' && i + 1 < text.size() && (text[i + 1] == '/' || text[i + 1] == '!')) out += "\\u003c";
    else out += text[i];
  }
  return out;
}

}  // namespace

std::string render_page(const std::string& title, const nlohmann::json& data) {
  const std::string& tpl = web_page_template();
  const std::pair<const char*, std::string> fills[] = {
      {"@ADAM_GENERATOR@", "adam 0.1.0"},
      {"@ADAM_TITLE@", xml_escape(title)},
      {"@ADAM_CSS@", web_page_css()},
      {"@ADAM_DATA@", script_safe_json(data)},
      {"@ADAM_SCRIPT@", web_page_script()},
  };
  // One pass over the template: inserted text is never searched for placeholders.
  std::string out;
  std::size_t pos = 0;
  while (pos < tpl.size()) {
    const std::size_t at = tpl.find('@', pos);
    if (at == std::string::npos) break;
    bool filled = false;
    for (const auto& [key, value] : fills) {
      if (tpl.compare(at, std::char_traits<char>::length(key), key) == 0) {
        out.append(tpl, pos, at - pos);
        out += value;
        pos = at + std::char_traits<char>::length(key);
        filled = true;
        break;
      }
    }
    if (!filled) {
      out.append(tpl, pos, at + 1 - pos);
      pos = at + 1;
    }
  }
  out.append(tpl, pos, std::string::npos);
  return out;
}

nlohmann::json rounded(double v, int digits) {
  if (!std::isfinite(v)) return nullptr;
  const double scale = std::pow(10.0, digits);
  const double r = std::round(v * scale) / scale;
  return r == 0.0 ? 0.0 : r;  // no "-0"
}

void write_text_atomically(const std::string& path, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path tmp = target.parent_path() / (target.filename().string() + ".tmp");
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("error while writing " + tmp.string());
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot write " + path);
  }
}

}  // namespace adam::detail
