# tl_analysis: read a run's outputs back (run_data), draw the paper's figures with PLplot
# (figures) and build the self-contained HTML report (report). It reads files only and
# never links the simulator.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOTCXX REQUIRED IMPORTED_TARGET plplot-c++)

# The report's web project (report/): npm ci when the lockfile changes (npm rewrites
# node_modules/.package-lock.json, so a current node_modules is left alone), then esbuild
# bundles report/src into one script and stylesheet, and the page is compiled in.
find_program(TL_NPM npm REQUIRED)
find_program(TL_NODE node REQUIRED)
set(_web ${PROJECT_SOURCE_DIR}/report)
set(_npm_stamp ${_web}/node_modules/.package-lock.json)
add_custom_command(
  OUTPUT ${_npm_stamp}
  COMMAND ${TL_NPM} ci --no-audit --no-fund --loglevel=error
  WORKING_DIRECTORY ${_web}
  DEPENDS ${_web}/package.json ${_web}/package-lock.json
  COMMENT "npm ci (report/)")
file(GLOB _web_src CONFIGURE_DEPENDS ${_web}/src/*.js ${_web}/src/*.css)
set(_bundle_dir ${CMAKE_CURRENT_BINARY_DIR}/report)
add_custom_command(
  OUTPUT ${_bundle_dir}/main.js ${_bundle_dir}/main.css
  COMMAND ${_web}/node_modules/.bin/esbuild ${_web}/src/main.js --bundle
          --minify --format=iife --target=es2020 --legal-comments=none --log-level=warning
          --outdir=${_bundle_dir}
  DEPENDS ${_web_src} ${_npm_stamp}
  COMMENT "esbuild: bundling the report's script")
set(_page_src ${CMAKE_CURRENT_BINARY_DIR}/report_template.cpp)
add_custom_command(
  OUTPUT ${_page_src}
  COMMAND ${CMAKE_COMMAND} -DTEMPLATE=${_web}/src/index.html -DJS=${_bundle_dir}/main.js
          -DCSS=${_bundle_dir}/main.css -DOUT=${_page_src}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_report.cmake
  DEPENDS ${_web}/src/index.html ${_bundle_dir}/main.js ${_bundle_dir}/main.css
          ${PROJECT_SOURCE_DIR}/cmake/embed_report.cmake
  COMMENT "Embedding the report page")

add_library(tl_analysis run_data.cpp figures.cpp report.cpp ${_page_src})
target_include_directories(tl_analysis PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tl_analysis PRIVATE PkgConfig::PLPLOTCXX nlohmann_json::nlohmann_json)
