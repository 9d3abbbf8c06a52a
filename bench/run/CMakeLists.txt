# bench_run: in process (a bare loop and a sweep case), the sim's LCM message pattern between two trivial
# processes, sim + controller, and the whole `echorig run`, as ratios.
if(TARGET echorig::scenario AND TARGET echorig::control_config AND TARGET echorig-sim
   AND TARGET echorig-controller AND TARGET echorig::sweep)
  find_package(nlohmann_json 3 CONFIG REQUIRED)
  add_executable(bench_run bench_run.cpp)
  target_link_libraries(bench_run PRIVATE benchmark::benchmark echorig::scenario
    echorig::control_config echorig::core echorig::run_supervisor echorig::sweep echorig::lcmtypes
    nlohmann_json::nlohmann_json echorig::warnings)
  target_compile_definitions(bench_run PRIVATE
    ECHORIG_SOURCE_DIR_STR="${ECHORIG_SOURCE_DIR}"
    ECHORIG_SIM_BIN="$<TARGET_FILE:echorig-sim>"
    ECHORIG_CONTROLLER_BIN="$<TARGET_FILE:echorig-controller>"
    ECHORIG_RUN_BIN="$<TARGET_FILE:echorig>")
  add_dependencies(bench_run echorig echorig-sim echorig-controller)
else()
  message(STATUS "bench_run: needs echorig-sim, echorig-controller and the scenario loader; skipped")
endif()
