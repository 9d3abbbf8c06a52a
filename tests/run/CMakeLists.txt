# echorig run: unit tests of the report library and the supervisor, and the
# end-to-end integration tests of `echorig run` (ports 17800-17899).
find_package(nlohmann_json 3 CONFIG REQUIRED)
echorig_add_gtest(test_run_report
  SOURCES test_report.cpp
  LIBS echorig::report echorig::lcmtypes nlohmann_json::nlohmann_json
  LABELS unit)
echorig_add_gtest(test_run_options
  SOURCES test_run_options.cpp
  LIBS echorig::run_options
  LABELS unit)
echorig_add_gtest(test_run_bus
  SOURCES test_run_bus.cpp
  LIBS echorig::run_session echorig::lcmtypes
  LABELS unit)
echorig_add_gtest(test_run_supervisor
  SOURCES test_supervisor.cpp
  LIBS echorig::run_supervisor Threads::Threads
  LABELS unit)

# End to end: needs the sim and the native controller (built by others).
if(TARGET echorig-sim AND TARGET echorig-controller AND LCM_LOGPLAYER_EXECUTABLE
   AND LCM_LOGGER_EXECUTABLE)
  echorig_add_gtest(test_run_integration
    SOURCES test_run_integration.cpp
    LIBS echorig::run_supervisor echorig::lcmtypes nlohmann_json::nlohmann_json Threads::Threads
    LABELS integration
    TIMEOUT 240)
  target_compile_definitions(test_run_integration PRIVATE
    ECHORIG_BIN="$<TARGET_FILE:echorig>"
    ECHORIG_CONTROLLER_BIN="$<TARGET_FILE:echorig-controller>"
    ECHORIG_LCM_LOGPLAYER="${LCM_LOGPLAYER_EXECUTABLE}"
    ECHORIG_LCM_LOGGER="${LCM_LOGGER_EXECUTABLE}"
    ECHORIG_SCENARIO_DIR="${ECHORIG_SOURCE_DIR}/scenarios")
  add_dependencies(test_run_integration echorig echorig-sim echorig-controller)
  # The controller beyond the paper's scene: rooms, two obstacles, a target
  # east, the point goal (scenarios/room-*.yaml, ...; ports 17870-17879).
  echorig_add_gtest(test_run_scenes
    SOURCES test_run_scenes.cpp
    LIBS echorig::run_supervisor nlohmann_json::nlohmann_json Threads::Threads
    LABELS integration
    TIMEOUT 240)
  target_compile_definitions(test_run_scenes PRIVATE
    ECHORIG_BIN="$<TARGET_FILE:echorig>"
    ECHORIG_SCENARIO_DIR="${ECHORIG_SOURCE_DIR}/scenarios")
  add_dependencies(test_run_scenes echorig echorig-sim echorig-controller)
else()
  message(STATUS "tests/run: echorig-sim / echorig-controller / lcm-logplayer missing: "
                 "integration tests of `echorig run` not registered")
endif()

# `echorig run --controller firmware`: needs the adapter, the emulated board
# and the firmware ELF (label hil).
if(TARGET test_run_integration AND TARGET echorig-hil AND TARGET echorig-avr
   AND ECHORIG_FW_AVAILABLE)
  echorig_add_gtest(test_run_firmware
    SOURCES test_run_firmware.cpp
    LIBS echorig::run_supervisor echorig::lcmtypes nlohmann_json::nlohmann_json Threads::Threads
    LABELS hil
    TIMEOUT 300)
  target_compile_definitions(test_run_firmware PRIVATE
    ECHORIG_BIN="$<TARGET_FILE:echorig>"
    ECHORIG_CONTROLLER_BIN="$<TARGET_FILE:echorig-controller>"
    ECHORIG_LCM_LOGPLAYER="${LCM_LOGPLAYER_EXECUTABLE}"
    ECHORIG_SCENARIO_DIR="${ECHORIG_SOURCE_DIR}/scenarios")
  add_dependencies(test_run_firmware echorig echorig-sim echorig-hil echorig-avr)
  if(TARGET echorig-fw-host)  # the host build of the firmware: a pty "board"
    target_compile_definitions(test_run_firmware PRIVATE
      ECHORIG_FW_HOST_BIN="$<TARGET_FILE:echorig-fw-host>")
    add_dependencies(test_run_firmware echorig-fw-host)
  endif()
  if(TARGET echorig_fw_avr)
    add_dependencies(test_run_firmware echorig_fw_avr)
  endif()
endif()

# Every flag of every program's --help is in its README (docs true to the code).
set(_flag_docs
  "$<TARGET_FILE:echorig> run" "README.md,src/run/README.md"
  "$<TARGET_FILE:echorig> sweep" "README.md,scenarios/sweeps/README.md")
foreach(_p IN ITEMS echorig-sim echorig-controller echorig-view)
  if(TARGET ${_p})
    list(APPEND _flag_docs "$<TARGET_FILE:${_p}>" "README.md,docs/controllers.md")
  endif()
endforeach()
if(TARGET echorig-hil)
  list(APPEND _flag_docs "$<TARGET_FILE:echorig-hil>" "hil/README.md")
endif()
if(TARGET echorig-fw-host)
  list(APPEND _flag_docs "$<TARGET_FILE:echorig-fw-host>" "hil/README.md,hil/firmware/README.md")
endif()
foreach(_p IN ITEMS echorig-avr echorig-cosim)
  if(TARGET ${_p})
    list(APPEND _flag_docs "$<TARGET_FILE:${_p}>" "hil/avr/README.md")
  endif()
endforeach()
add_test(NAME docs.flags_documented
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/flags_documented.sh ${ECHORIG_SOURCE_DIR} ${_flag_docs})
set_tests_properties(docs.flags_documented PROPERTIES LABELS unit TIMEOUT 60)
