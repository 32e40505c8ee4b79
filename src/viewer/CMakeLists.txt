# adam_viewer: the replay and report pages (docs/viewer.md). Depends on adam_sim and
# adam_geometry; nothing below it depends on it.
#
# The page script is web/src/main.js bundled with three.js (web/node_modules, pinned by
# web/package-lock.json) by esbuild (web/build.mjs, needs Node.js); embed.cmake writes the
# bundle, the template and the style into a generated C++ source, so the `adam` binary
# writes self-contained pages that need no network.
set(ADAM_WEB_DIR ${PROJECT_SOURCE_DIR}/web)
foreach(required node_modules/three/package.json node_modules/esbuild/package.json)
  if(NOT EXISTS ${ADAM_WEB_DIR}/${required})
    message(FATAL_ERROR
      "adam_viewer: ${ADAM_WEB_DIR}/${required} is missing: the replay pages embed three.js "
      "from web/node_modules. Run scripts/setup_web.sh (it installs Node.js, npm and Chromium "
      "when missing and runs `npm ci` in web/), then configure again.")
  endif()
endforeach()
find_program(ADAM_NODE NAMES node nodejs REQUIRED)   # Debian package nodejs, via scripts/setup_web.sh

set(ADAM_WEB_SOURCES
  ${ADAM_WEB_DIR}/src/main.js
  ${ADAM_WEB_DIR}/src/replay.js
  ${ADAM_WEB_DIR}/src/plots.js
)
set(bundle ${CMAKE_CURRENT_BINARY_DIR}/adam_pages.js)
add_custom_command(
  OUTPUT ${bundle}
  COMMAND ${ADAM_NODE} ${ADAM_WEB_DIR}/build.mjs ${bundle}
  DEPENDS ${ADAM_WEB_DIR}/build.mjs ${ADAM_WEB_SOURCES} ${ADAM_WEB_DIR}/package-lock.json
          ${ADAM_WEB_DIR}/node_modules/three/package.json
  COMMENT "Bundling the page script with three.js (web/build.mjs)"
  VERBATIM)
set(assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
# name=path pairs joined by '|' (a ';' would split the command's argument).
set(assets "web_page_template=${ADAM_WEB_DIR}/templates/page.html|web_page_script=${bundle}|web_page_css=${ADAM_WEB_DIR}/src/page.css")
add_custom_command(
  OUTPUT ${assets_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUT=${assets_cpp} "-DASSETS=${assets}" -P ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake ${bundle} ${ADAM_WEB_DIR}/templates/page.html ${ADAM_WEB_DIR}/src/page.css
  COMMENT "Embedding the page assets (src/viewer/embed.cmake)"
  VERBATIM)

add_library(adam_viewer
  page_writer.cpp
  replay_page.cpp
  report_page.cpp
  ${assets_cpp}
)
target_include_directories(adam_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adam_viewer
  PUBLIC adam_sim adam_geometry adam_core
  PRIVATE nlohmann_json::nlohmann_json)
