# liveview/: the browser view (docs/live.md "Browser view") — the embedded HTTP/WebSocket server (CivetWeb, the only
# user), the page and its assets (web/, compiled into the library), a finished run directory as frames to scrub,
# the browser's mouse as a teleop::HapticDriver.
set(liveview_web_files index.html view.js scene.js plots.js hand.js style.css)
set(liveview_web_paths "")
foreach(file IN LISTS liveview_web_files)
  list(APPEND liveview_web_paths ${CMAKE_CURRENT_SOURCE_DIR}/web/${file})
endforeach()
string(REPLACE ";" "," liveview_web_list "${liveview_web_files}")
set(liveview_embedded ${CMAKE_CURRENT_BINARY_DIR}/web_assets_data.cc)
add_custom_command(
  OUTPUT ${liveview_embedded}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${liveview_embedded} -DBASE=${CMAKE_CURRENT_SOURCE_DIR}/web
          -DFILES=${liveview_web_list} -P ${PROJECT_SOURCE_DIR}/cmake/NanoteleopEmbedFiles.cmake
  DEPENDS ${liveview_web_paths} ${PROJECT_SOURCE_DIR}/cmake/NanoteleopEmbedFiles.cmake
  COMMENT "Embedding liveview/web into the library"
  VERBATIM)

file(GLOB liveview_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
nanoteleop_add_library(liveview
  SOURCES ${liveview_sources} ${liveview_embedded}
  PUBLIC_LIBS nanoteleop::live nanoteleop::teleop nanoteleop::common
  PRIVATE_LIBS nanoteleop::runner nanoteleop::assembly nanoteleop::config civetweb::civetweb nlohmann_json::nlohmann_json)
target_compile_definitions(nanoteleop_liveview PRIVATE NANOTELEOP_THREE_JS_DIR="${NANOTELEOP_THREE_JS_DIR}")
