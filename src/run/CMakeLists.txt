find_package(CLI11 CONFIG REQUIRED)          # libcli11-dev
find_package(nlohmann_json 3 CONFIG REQUIRED)  # nlohmann-json3-dev

# echorig_report: the pure report library (metrics from a message stream,
# summary.json, trajectory.csv, trajectory.svg). No processes, no sockets.
# It decodes through the bridge (wire.cpp): no lcm-gen types here.
add_library(echorig_report STATIC
  report.cpp
  svg.cpp
  wire.cpp
)
add_library(echorig::report ALIAS echorig_report)
target_include_directories(echorig_report PUBLIC ${ECHORIG_SOURCE_DIR}/include)
target_link_libraries(echorig_report PUBLIC echorig::bridge echorig::lcmtypes
                      PRIVATE nlohmann_json::nlohmann_json echorig::warnings)
if(TARGET echorig::core)
  target_link_libraries(echorig_report PUBLIC echorig::core)
  target_compile_definitions(echorig_report PRIVATE ECHORIG_HAVE_GEOMETRY=1)
endif()

# The thin process supervisor (fork/exec, process groups, /proc look-ups).
add_library(echorig_run_supervisor STATIC supervisor.cpp)
add_library(echorig::run_supervisor ALIAS echorig_run_supervisor)
target_include_directories(echorig_run_supervisor PUBLIC ${ECHORIG_SOURCE_DIR}/include)
target_link_libraries(echorig_run_supervisor PRIVATE echorig::warnings)

# The command line of `echorig` (pure: parsing and checks only).
add_library(echorig_run_options STATIC run_options.cpp)
add_library(echorig::run_options ALIAS echorig_run_options)
target_include_directories(echorig_run_options PUBLIC ${ECHORIG_SOURCE_DIR}/include)
target_link_libraries(echorig_run_options PRIVATE CLI11::CLI11 echorig::warnings)

# One experiment: the child table, the bus/recorder, the steps
# (run_session.hpp: run_experiment()).
add_library(echorig_run_session STATIC children.cpp run_bus.cpp run_session.cpp udpm_receiver.cpp)
add_library(echorig::run_session ALIAS echorig_run_session)
target_include_directories(echorig_run_session PUBLIC ${ECHORIG_SOURCE_DIR}/include)
target_link_libraries(echorig_run_session
  PUBLIC echorig::run_options echorig::report echorig::run_supervisor
  PRIVATE echorig::view echorig::lcmtypes echorig::warnings)
if(TARGET echorig::core)
  target_link_libraries(echorig_run_session PRIVATE echorig::core)
  target_compile_definitions(echorig_run_session PRIVATE ECHORIG_HAVE_DEFAULT_SCENARIO=1)
endif()
if(TARGET echorig::scenario)
  target_link_libraries(echorig_run_session PRIVATE echorig::scenario)
  target_compile_definitions(echorig_run_session PRIVATE ECHORIG_HAVE_SCENARIO_IO=1)
endif()

# The `echorig` executable (subcommand `run`): a thin main. Its sibling
# programs are found at run time relative to it (children.hpp), in the
# build tree or installed (libexec/echorig/).
add_executable(echorig main.cpp)
target_link_libraries(echorig PRIVATE echorig::run_session echorig::run_options
                      echorig::sweep echorig::warnings)
target_compile_definitions(echorig PRIVATE ECHORIG_VERSION="${PROJECT_VERSION}")
