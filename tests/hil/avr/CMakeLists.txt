# Tests of echorig-avr, the emulated ATmega162 board (label hil). Without
# simavr/libelf (no echorig-avr) a single test reports what is missing and
# is skipped; without avr-gcc the firmware-based tests skip themselves.
if(NOT TARGET echorig-avr)
  set(_why "${ECHORIG_AVR_EMU_MISSING}")
  if(NOT _why)
    set(_why "echorig-avr not built")
  endif()
  echorig_hil_missing_test(hil_avr_emulator_skipped "echorig-avr tests need ${_why}")
  return()
endif()

if(DEFINED ECHORIG_FW_ELF AND ECHORIG_FW_AVAILABLE)
  set(_fw_elf "${ECHORIG_FW_ELF}")
  set(_fw_hang_elf "${ECHORIG_FW_HANG_ELF}")
  set(_fw_hang_tick "${ECHORIG_FW_TEST_HANG_TICK}")
else()
  set(_fw_elf "")
  set(_fw_hang_elf "")
endif()
if(NOT _fw_hang_tick)
  set(_fw_hang_tick 0)
endif()
# The firmware-in-the-loop tests need the HIL protocol codec.
set(_sources test_avr_emulator.cpp)
set(_libs echorig::avr echorig::lcmtypes)
if(TARGET echorig::hil_protocol)
  list(APPEND _sources test_avr_firmware_loop.cpp)
  list(APPEND _libs echorig::hil_protocol)
endif()
set(_fcpu "${ECHORIG_AVR_TESTFW_F_CPU}")
if(NOT _fcpu)
  set(_fcpu 14745600)
endif()

echorig_add_gtest(test_avr_options
  SOURCES test_avr_options.cpp
  LIBS echorig::avr_options
  LABELS unit)

echorig_add_gtest(test_avr_emulator
  SOURCES ${_sources}
  LIBS ${_libs}
  LABELS hil
  TIMEOUT 120)
target_include_directories(test_avr_emulator PRIVATE
  ${ECHORIG_SOURCE_DIR}/hil/avr/testfw)
target_compile_definitions(test_avr_emulator PRIVATE
  ECHORIG_AVR_EXE="$<TARGET_FILE:echorig-avr>"
  ECHORIG_AVR_TESTFW_DIR="${ECHORIG_AVR_TESTFW_DIR}"
  ECHORIG_AVR_F_CPU=${_fcpu}u
  ECHORIG_FW_ELF="${_fw_elf}"
  ECHORIG_FW_HANG_ELF="${_fw_hang_elf}"
  ECHORIG_FW_TEST_HANG_TICK=${_fw_hang_tick}u)
add_dependencies(test_avr_emulator echorig-avr)
if(TARGET echorig_avr_testfw)
  add_dependencies(test_avr_emulator echorig_avr_testfw)
endif()
if(_fw_elf AND TARGET echorig_fw_avr)
  add_dependencies(test_avr_emulator echorig_fw_avr)
endif()

# The robot's virtual devices, in-process (no simavr needed by the logic).
echorig_add_gtest(test_avr_devices
  SOURCES test_avr_devices.cpp
  LIBS echorig::avr_devices echorig_fw_portable
  LABELS unit)

# Robot mode closed-loop at pin level (co-simulation): one paper run with
# every pin check, the closed-loop result and determinism; then the same
# through `echorig run --controller firmware-robot`.
if(DEFINED ECHORIG_FW_ROBOT_ELF AND ECHORIG_FW_AVAILABLE)
  set(_fw_robot_elf "${ECHORIG_FW_ROBOT_ELF}")
  set(_fw_robot_offsets "${ECHORIG_FW_ROBOT_OFFSETS}")
else()
  set(_fw_robot_elf "/nonexistent/echorig-fw-robot.elf")
  set(_fw_robot_offsets "/nonexistent/echorig-fw-robot.offsets.txt")
endif()
echorig_add_gtest(test_avr_cosim
  SOURCES test_avr_cosim.cpp
  LIBS echorig::avr_cosim echorig::sweep echorig::report echorig::scenario
  LABELS hil
  TIMEOUT 600)
target_include_directories(test_avr_cosim PRIVATE ${ECHORIG_SOURCE_DIR}/tests/hil)
target_compile_definitions(test_avr_cosim PRIVATE
  ECHORIG_FW_ROBOT_ELF="${_fw_robot_elf}"
  ECHORIG_FW_ROBOT_OFFSETS="${_fw_robot_offsets}"
  ECHORIG_SCENARIO_DIR="${ECHORIG_SOURCE_DIR}/scenarios")
if(TARGET echorig_fw_avr)
  add_dependencies(test_avr_cosim echorig_fw_avr)
endif()

# echorig-cosim as a program and under `echorig run --controller firmware-robot`.
find_package(nlohmann_json QUIET)
find_package(Threads QUIET)
if(TARGET echorig AND TARGET echorig::run_supervisor AND TARGET nlohmann_json::nlohmann_json)
  echorig_add_gtest(test_avr_cosim_run
    SOURCES test_avr_cosim_run.cpp
    LIBS echorig::run_supervisor nlohmann_json::nlohmann_json Threads::Threads
    LABELS hil
    TIMEOUT 400)
  target_include_directories(test_avr_cosim_run PRIVATE ${ECHORIG_SOURCE_DIR}/tests/hil
                             ${ECHORIG_SOURCE_DIR}/tests/run)
  target_compile_definitions(test_avr_cosim_run PRIVATE
    ECHORIG_BIN="$<TARGET_FILE:echorig>"
    ECHORIG_COSIM_BIN="$<TARGET_FILE:echorig-cosim>"
    ECHORIG_SCENARIO_DIR="${ECHORIG_SOURCE_DIR}/scenarios"
    ECHORIG_FW_ROBOT_ELF="${_fw_robot_elf}")
  add_dependencies(test_avr_cosim_run echorig echorig-cosim)
  if(TARGET echorig_fw_avr)
    add_dependencies(test_avr_cosim_run echorig_fw_avr)
  endif()
endif()
