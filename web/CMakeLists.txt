# The designer page (web/): `npm ci` from the committed lock file, then esbuild bundles src/ with
# three.js into ${PROJECT_BINARY_DIR}/designer, which `dodeca serve` serves (no network needed then).
# Without node and npm the page is skipped and `dodeca serve` serves the JSON API alone.
find_program(DODECA_NODE node)
find_program(DODECA_NPM npm)
if(NOT DODECA_NODE OR NOT DODECA_NPM)
  message(STATUS "node/npm not found: the designer page is not built (scripts/install-deps.sh installs them)")
  return()
endif()

set(node_stamp ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/.package-lock.json)
add_custom_command(
  OUTPUT ${node_stamp}
  COMMAND ${CMAKE_COMMAND} -E env PUPPETEER_SKIP_DOWNLOAD=1 ${DODECA_NPM} ci --no-audit --no-fund --loglevel=error
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "npm ci (web/: three, esbuild, puppeteer-core)")

set(web_out ${PROJECT_BINARY_DIR}/designer)
file(GLOB web_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.js)
add_custom_command(
  OUTPUT ${web_out}/app.js ${web_out}/index.html ${web_out}/style.css
  COMMAND ${DODECA_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs ${web_out}
  DEPENDS ${web_srcs} ${CMAKE_CURRENT_SOURCE_DIR}/index.html ${CMAKE_CURRENT_SOURCE_DIR}/style.css
          ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs ${node_stamp}
  COMMENT "esbuild: the designer page -> ${web_out}")
add_custom_target(dodeca_web ALL DEPENDS ${web_out}/app.js ${web_out}/index.html ${web_out}/style.css)
if(DODECA_INSTALL)
  # Beside the installed CLI: `dodeca serve` finds <prefix>/share/dodeca/designer from its own path.
  include(GNUInstallDirs)
  install(DIRECTORY ${web_out}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/dodeca/designer)
endif()

# Browser tests: headless Chromium driven by puppeteer-core (tests/web/).
find_program(DODECA_CHROMIUM NAMES chromium chromium-browser)
if(DODECA_BUILD_TESTS AND DODECA_CHROMIUM)
  add_test(NAME web.designer
           COMMAND ${DODECA_NODE} --test --test-reporter=spec ${PROJECT_SOURCE_DIR}/tests/web/designer.test.mjs)
  set_tests_properties(web.designer PROPERTIES TIMEOUT 600 ENVIRONMENT
    "DODECA_CLI=$<TARGET_FILE:dodeca_cli>;DODECA_WEB_DIR=${web_out};DODECA_WEB_SRC=${CMAKE_CURRENT_SOURCE_DIR};DODECA_CHROMIUM=${DODECA_CHROMIUM};DODECA_SCREENSHOTS=${PROJECT_BINARY_DIR}/screenshots;DODECA_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
elseif(DODECA_BUILD_TESTS)
  message(STATUS "chromium not found: the browser tests of the designer are not registered")
endif()
