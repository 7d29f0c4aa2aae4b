# The page of `trussplan serve`: web/src bundled with three.js by esbuild (both from npm, pinned by
# package-lock.json) into build/web, which the binary serves. Nothing is fetched at run time.
set(TRUSSPLAN_WEB_OUTPUT_DIR "" PARENT_SCOPE)
if(NOT TRUSSPLAN_WEB)
  message(STATUS "TRUSSPLAN_WEB is OFF: trussplan serve answers its JSON API without the page")
  return()
endif()
find_program(TRUSSPLAN_NODE node)
find_program(TRUSSPLAN_NPM npm)
if(NOT TRUSSPLAN_NODE OR NOT TRUSSPLAN_NPM)
  message(WARNING "node or npm not found: the viewer page of trussplan serve and the browser "
                  "tests are not built (scripts/install-deps.sh installs them; "
                  "-DTRUSSPLAN_WEB=OFF silences this)")
  return()
endif()

set(out "${CMAKE_BINARY_DIR}/web")
set(TRUSSPLAN_WEB_OUTPUT_DIR "${out}" PARENT_SCOPE)
# `npm ci` again whenever package.json or the lock file is newer than the installed tree.
set(installed "${CMAKE_CURRENT_SOURCE_DIR}/node_modules/.package-lock.json")
add_custom_command(
  OUTPUT "${installed}"
  COMMAND "${TRUSSPLAN_NPM}" ci --no-audit --no-fund --loglevel=error
  WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}"
  DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/package.json" "${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json"
  COMMENT "npm ci in web/ (three.js, esbuild, playwright-core)"
  VERBATIM)
file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.js")
add_custom_command(
  OUTPUT "${out}/index.html" "${out}/viewer.js" "${out}/viewer.css"
  COMMAND "${TRUSSPLAN_NODE}" "${CMAKE_CURRENT_SOURCE_DIR}/build.mjs" "${out}"
  WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}"
  DEPENDS "${installed}" "${CMAKE_CURRENT_SOURCE_DIR}/build.mjs"
          "${CMAKE_CURRENT_SOURCE_DIR}/index.html" "${CMAKE_CURRENT_SOURCE_DIR}/viewer.css"
          ${sources}
  COMMENT "Bundling the viewer page into ${out}"
  VERBATIM)
add_custom_target(trussplan_web ALL DEPENDS "${out}/index.html" "${out}/viewer.js"
                                            "${out}/viewer.css")
