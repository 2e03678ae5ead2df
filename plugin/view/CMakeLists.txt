# The browser viewer: the run's recording (Recording) and the page (Page). three.js is Debian's
# libjs-three (r111), copied with the viewer's script into the build tree at configure time and
# installed into share/soro/viewer; `soro view` embeds them in each page, so the page fetches nothing.
target_sources(soro PRIVATE Recording.cpp Page.cpp)
target_link_libraries(soro PRIVATE nlohmann_json::nlohmann_json)

set(SORO_THREE_JS_DIR /usr/share/javascript/three CACHE PATH "Debian's libjs-three (three.min.js, examples/js/controls/OrbitControls.js)")
set(SORO_VIEWER_ASSETS_DIR ${PROJECT_BINARY_DIR}/share/soro/viewer CACHE INTERNAL "")
if(NOT EXISTS ${SORO_THREE_JS_DIR}/three.min.js OR NOT EXISTS ${SORO_THREE_JS_DIR}/examples/js/controls/OrbitControls.js)
  message(FATAL_ERROR "three.js not found in ${SORO_THREE_JS_DIR}: install Debian's libjs-three (./setup.sh does)")
endif()
configure_file(${SORO_THREE_JS_DIR}/three.min.js ${SORO_VIEWER_ASSETS_DIR}/three.min.js COPYONLY)
configure_file(${SORO_THREE_JS_DIR}/examples/js/controls/OrbitControls.js ${SORO_VIEWER_ASSETS_DIR}/OrbitControls.js COPYONLY)
configure_file(viewer.js ${SORO_VIEWER_ASSETS_DIR}/viewer.js COPYONLY)
configure_file(viewer.css ${SORO_VIEWER_ASSETS_DIR}/viewer.css COPYONLY)
install(DIRECTORY ${SORO_VIEWER_ASSETS_DIR}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/soro/viewer)
# Where an installed soro finds them, relative to its executable (plugin/app/main.cpp).
file(RELATIVE_PATH SORO_VIEWER_ASSETS_FROM_BIN /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_DATADIR}/soro/viewer)
set(SORO_VIEWER_ASSETS_FROM_BIN ${SORO_VIEWER_ASSETS_FROM_BIN} CACHE INTERNAL "")
