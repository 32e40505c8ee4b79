// The page assets embedded at build time (src/viewer/embed.cmake, from web/).
#pragma once

#include <string>

namespace adam::detail {

const std::string& web_page_template();  ///< web/templates/page.html, with @ADAM_...@ placeholders
const std::string& web_page_script();     ///< web/src/main.js bundled with three.js by web/build.mjs
const std::string& web_page_css();        ///< web/src/page.css

}  // namespace adam::detail
