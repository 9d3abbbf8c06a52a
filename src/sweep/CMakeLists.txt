# echorig_sweep: sweep specs, generated families, the in-process runner and
# its outputs (results.csv, summary.json, report.html, merge). The command
# `echorig sweep` is sweep_main() (command.cpp), called from src/run/main.cpp.
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
add_library(echorig_sweep STATIC
  spec_yaml.cpp
  spec.cpp
  spec_cases.cpp
  generator.cpp
  run_case.cpp
  wire_values.cpp
  run_process.cpp
  results.cpp
  stats.cpp
  outputs.cpp
  report_html.cpp
  runner.cpp
  command.cpp
)
add_library(echorig::sweep ALIAS echorig_sweep)
target_include_directories(echorig_sweep PUBLIC ${ECHORIG_SOURCE_DIR}/include)
target_link_libraries(echorig_sweep
  PUBLIC echorig::report echorig::scenario echorig::core
  PRIVATE echorig::control_config echorig::bridge PkgConfig::YAMLCPP
          nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads echorig::warnings)
