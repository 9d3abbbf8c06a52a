# echorig sweep: spec/generator/results unit tests, and `echorig sweep`
# end to end (against `echorig run`, shards, merge, interrupt).
echorig_add_gtest(test_sweep_spec
  SOURCES test_sweep_spec.cpp
  LIBS echorig::sweep echorig::scenario echorig::core
  LABELS unit)
target_compile_definitions(test_sweep_spec PRIVATE ECHORIG_SOURCE_DIR="${ECHORIG_SOURCE_DIR}")

echorig_add_gtest(test_wire_values
  SOURCES test_wire_values.cpp
  LIBS echorig::sweep echorig::bridge
  LABELS unit)

if(TARGET echorig AND TARGET echorig-sim AND TARGET echorig-controller AND LCM_LOGGER_EXECUTABLE)
  find_package(nlohmann_json 3 REQUIRED)
  echorig_add_gtest(test_sweep_cli
    SOURCES test_sweep_cli.cpp
    LIBS echorig::sweep nlohmann_json::nlohmann_json
    LABELS integration
    TIMEOUT 300)
  target_compile_definitions(test_sweep_cli PRIVATE
    ECHORIG_BIN="$<TARGET_FILE:echorig>"
    ECHORIG_SWEEP_SPECS="${CMAKE_CURRENT_SOURCE_DIR}/specs"
    ECHORIG_SOURCE_DIR="${ECHORIG_SOURCE_DIR}")
  add_dependencies(test_sweep_cli echorig echorig-sim echorig-controller)
endif()

# The page in headless Chromium, and the GNU parallel recipe (skipped, exit
# 77, where the tool is missing).
if(TARGET echorig)
  add_test(NAME sweep.report_in_chromium
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_in_chromium.sh $<TARGET_FILE:echorig>
            ${CMAKE_CURRENT_SOURCE_DIR}/specs/report.yaml)
  add_test(NAME sweep.parallel_recipe
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/parallel_recipe.sh $<TARGET_FILE:echorig>
            ${CMAKE_CURRENT_SOURCE_DIR}/specs/small.yaml)
  set_tests_properties(sweep.report_in_chromium sweep.parallel_recipe PROPERTIES
    LABELS integration SKIP_RETURN_CODE 77 TIMEOUT 240)
endif()

# The Slurm job-array recipe on a private single-node cluster the test
# starts itself (munged, slurmctld, slurmd in a temp dir); label cluster;
# skipped (exit 77) without slurm-wlm/munge or without root.
if(TARGET echorig)
  add_test(NAME sweep.slurm_array
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_array.sh $<TARGET_FILE:echorig>
            ${CMAKE_CURRENT_SOURCE_DIR}/specs/small.yaml
            ${ECHORIG_SOURCE_DIR}/scripts/slurm/sweep.sbatch)
  set_tests_properties(sweep.slurm_array PROPERTIES
    LABELS cluster SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# --controller firmware: needs the emulated board and the firmware ELF.
if(TARGET echorig AND TARGET echorig-avr AND TARGET echorig-hil AND ECHORIG_FW_AVAILABLE)
  add_test(NAME sweep.firmware_equals_native
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/firmware_equals_native.sh $<TARGET_FILE:echorig>
            ${CMAKE_CURRENT_SOURCE_DIR}/specs/firmware.yaml)
  set_tests_properties(sweep.firmware_equals_native PROPERTIES LABELS hil TIMEOUT 240)
endif()

# scripts/sweep-failure-kinds and scripts/dev: --help and bad arguments.
add_test(NAME sweep.scripts_cli
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts_cli.sh ${ECHORIG_SOURCE_DIR})
set_tests_properties(sweep.scripts_cli PROPERTIES LABELS unit TIMEOUT 60)
