# The HTML report's front end: report/src (JS, CSS, page template) bundled by
# report/build.mjs with esbuild from npm (installed by `npm ci` here, which
# scripts/setup.sh runs) into one self-contained template page,
# ${CMAKE_BINARY_DIR}/report_template.html, and a C++ source embedding it that
# is compiled into snakesim_lib (src/io/report.cpp fills in the data).
find_program(SNAKESIM_NODE NAMES node nodejs REQUIRED)

file(GLOB SNAKESIM_REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*)
set(SNAKESIM_REPORT_TEMPLATE ${CMAKE_BINARY_DIR}/report_template.html)
set(SNAKESIM_REPORT_TEMPLATE_CPP ${CMAKE_BINARY_DIR}/report_template.cpp)

if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/esbuild/package.json)
  message(WARNING "report/node_modules is missing: run scripts/setup.sh (or `npm ci` in report/) before building")
endif()

add_custom_command(
  OUTPUT ${SNAKESIM_REPORT_TEMPLATE} ${SNAKESIM_REPORT_TEMPLATE_CPP}
  COMMAND ${SNAKESIM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs
          --out ${SNAKESIM_REPORT_TEMPLATE} --cpp ${SNAKESIM_REPORT_TEMPLATE_CPP}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs ${SNAKESIM_REPORT_SOURCES}
          ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  COMMENT "Bundling the HTML report template (report/build.mjs)"
  VERBATIM)
add_custom_target(snakesim_report_template
  DEPENDS ${SNAKESIM_REPORT_TEMPLATE} ${SNAKESIM_REPORT_TEMPLATE_CPP})

# The library carries the template (the snakesim binary needs no file at run time).
target_sources(snakesim_lib PRIVATE ${SNAKESIM_REPORT_TEMPLATE_CPP})
add_dependencies(snakesim_lib snakesim_report_template)
