# reports/: see README.md
set(sweep_page_files ${CMAKE_CURRENT_SOURCE_DIR}/page/index.html ${CMAKE_CURRENT_SOURCE_DIR}/page/sweep.js
                     ${CMAKE_CURRENT_SOURCE_DIR}/page/sweep.css ${CMAKE_CURRENT_SOURCE_DIR}/page/page_common.js
                     ${CMAKE_CURRENT_SOURCE_DIR}/page/page_common.css)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/sweep_page_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/sweep_page_assets.cpp
          "-DASSETS=index.html|${CMAKE_CURRENT_SOURCE_DIR}/page/index.html|sweep.js|${CMAKE_CURRENT_SOURCE_DIR}/page/sweep.js|sweep.css|${CMAKE_CURRENT_SOURCE_DIR}/page/sweep.css|page_common.js|${CMAKE_CURRENT_SOURCE_DIR}/page/page_common.js|page_common.css|${CMAKE_CURRENT_SOURCE_DIR}/page/page_common.css"
          -DHEADER=reports/sweep_page_assets.h -DNAMESPACE=mpshade::reports -DTYPE=SweepPageAsset
          -DFUNCTION=sweep_page_assets -P ${PROJECT_SOURCE_DIR}/cmake/embed_text_files.cmake
  DEPENDS ${sweep_page_files} ${PROJECT_SOURCE_DIR}/cmake/embed_text_files.cmake
  COMMENT "Embedding the sweep report's page, script and styles"
  VERBATIM)
mpshade_add_library(mpshade_reports
  SOURCES precision_sweep.cpp sweep_advisor.cpp sweep_report.cpp chart_js.cpp
          ${CMAKE_CURRENT_BINARY_DIR}/sweep_page_assets.cpp
  DEPENDS mpshade_conformance_runner nlohmann_json::nlohmann_json)
