# reports/: see README.md
mpshade_add_library(mpshade_reports
  SOURCES precision_sweep.cpp
  DEPENDS mpshade_conformance_runner nlohmann_json::nlohmann_json)
