# Firmware-in-the-loop benchmarks, a plain reporting program:
#   bench_hil_loop [--out FILE] [--port-base P]   (or: the target bench_hil_loop_report)
# cycles per control tick (echorig-avr report + per SENSOR tick), wf_step alone
# on the ATmega162 (bench firmware wfstep.elf; area and point goal), flash/RAM, round trip vs wire
# time, emulated MHz per host core, real-time factor. Figures: docs/hil-benchmarks.md.
# Needs the processes, echorig-avr's library, the firmware ELF and avr-gcc.
set(_need_targets echorig-sim echorig-controller echorig-hil echorig-avr echorig::avr
    echorig::hil_protocol echorig::core echorig::control_config echorig::scenario)
foreach(_t ${_need_targets})
  if(NOT TARGET ${_t})
    message(STATUS "bench_hil_loop: ${_t} not available; skipped")
    return()
  endif()
endforeach()
if(NOT ECHORIG_FW_AVAILABLE OR NOT ECHORIG_AVR_GCC)
  message(STATUS "bench_hil_loop: needs the firmware ELF and avr-gcc; skipped")
  return()
endif()
if(DEFINED ECHORIG_FW_F_CPU AND ECHORIG_FW_F_CPU)
  set(_fcpu ${ECHORIG_FW_F_CPU})
else()
  set(_fcpu 14745600)
endif()

# wf_step alone on the AVR: the control tests' firmware (tests/control/wfcore_fw.c,
# as avr_core.cpp below), compiled with the real firmware's flags
# (hil/firmware/avr/CMakeLists.txt) so wf_step's code is the same.
set(_wf_elf ${CMAKE_CURRENT_BINARY_DIR}/wfstep.elf)
add_custom_command(
  OUTPUT ${_wf_elf}
  COMMAND ${ECHORIG_AVR_GCC} -mmcu=atmega162 -DF_CPU=${_fcpu}UL -std=c99 -Os -flto
          -mcall-prologues -mrelax -mstrict-X -fno-tree-scev-cprop -fno-split-wide-types
          -ffunction-sections -fdata-sections
          -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
          -I${ECHORIG_SOURCE_DIR}/include -I${ECHORIG_SOURCE_DIR}/hil/protocol/include
          -Wl,--gc-sections -o ${_wf_elf}
          ${ECHORIG_SOURCE_DIR}/tests/control/wfcore_fw.c
          ${ECHORIG_SOURCE_DIR}/src/control/wallfollow.c
          ${ECHORIG_SOURCE_DIR}/hil/protocol/src/protocol.c
  DEPENDS ${ECHORIG_SOURCE_DIR}/tests/control/wfcore_fw.c
          ${ECHORIG_SOURCE_DIR}/src/control/wallfollow.c
          ${ECHORIG_SOURCE_DIR}/include/echorig/control/wallfollow.h
          ${ECHORIG_SOURCE_DIR}/hil/protocol/src/protocol.c
          ${ECHORIG_SOURCE_DIR}/hil/protocol/include/echorig/hil/protocol.h
  COMMENT "avr-gcc wfstep.elf (wf_step cost benchmark firmware)"
  VERBATIM)
add_custom_target(echorig_bench_wfstep_fw DEPENDS ${_wf_elf})

# The point goal's wf_step cost: an in-process closed loop through the
# control tests' AvrCore (tests/control/avr_core.cpp).
add_executable(bench_hil_loop bench_hil_loop.cpp
  ${ECHORIG_SOURCE_DIR}/tests/hil/loop/loop_support.cpp
  ${ECHORIG_SOURCE_DIR}/tests/control/avr_core.cpp)
target_include_directories(bench_hil_loop PRIVATE ${ECHORIG_SOURCE_DIR}/tests/hil/loop
  ${ECHORIG_SOURCE_DIR}/tests/control)
target_link_libraries(bench_hil_loop PRIVATE echorig::avr echorig::hil_protocol
  echorig::lcmtypes echorig::core echorig::control_config echorig::scenario echorig::warnings)
target_compile_definitions(bench_hil_loop PRIVATE
  ECHORIG_SIM_EXE="$<TARGET_FILE:echorig-sim>"
  ECHORIG_CONTROLLER_EXE="$<TARGET_FILE:echorig-controller>"
  ECHORIG_HIL_EXE="$<TARGET_FILE:echorig-hil>"
  ECHORIG_AVR_EXE="$<TARGET_FILE:echorig-avr>"
  ECHORIG_FW_ELF="${ECHORIG_FW_ELF}"
  ECHORIG_WFSTEP_ELF="${_wf_elf}"
  ECHORIG_SCENARIO_DIR="${ECHORIG_SOURCE_DIR}/scenarios")
add_dependencies(bench_hil_loop echorig_bench_wfstep_fw echorig-sim echorig-controller
  echorig-hil echorig-avr)
if(TARGET echorig_fw_avr)
  add_dependencies(bench_hil_loop echorig_fw_avr)
endif()
# Runs it and writes the figures next to the binary (not part of ctest).
add_custom_target(bench_hil_loop_report
  COMMAND bench_hil_loop --out ${CMAKE_CURRENT_BINARY_DIR}/bench_hil_loop.md
  DEPENDS bench_hil_loop
  USES_TERMINAL VERBATIM)
