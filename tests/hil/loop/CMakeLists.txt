# Firmware in the loop: the recorded sensor stream of a paper run
# fed to the native controller and to the real ATmega162 ELF in echorig-avr
# (via echorig-hil) gives identical commands, tick for tick (label hil,
# LCM ports 17950-17999). Without simavr / avr-gcc / the firmware / one of
# the processes, one placeholder test says what is missing and is skipped.
set(_loop_missing "")
foreach(_t echorig-sim echorig-controller echorig-hil echorig-avr)
  if(NOT TARGET ${_t})
    list(APPEND _loop_missing "${_t}")
  endif()
endforeach()
if(NOT TARGET echorig-avr AND ECHORIG_AVR_EMU_MISSING)
  list(APPEND _loop_missing "(echorig-avr needs ${ECHORIG_AVR_EMU_MISSING})")
endif()
if(NOT ECHORIG_FW_AVAILABLE)
  if(ECHORIG_FW_MISSING)
    list(APPEND _loop_missing "the firmware ELF: ${ECHORIG_FW_MISSING}")
  else()
    list(APPEND _loop_missing "the firmware ELF (gcc-avr, avr-libc)")
  endif()
endif()

# The support library (processes, LCM record / replay) is also used by
# bench/hil/loop.
add_library(echorig_hil_loop_support STATIC loop_support.cpp)
target_include_directories(echorig_hil_loop_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(echorig_hil_loop_support
  PUBLIC echorig::lcmtypes PRIVATE echorig::warnings)

if(_loop_missing)
  string(REPLACE ";" ", " _loop_missing "${_loop_missing}")
  echorig_hil_missing_test(hil_loop_equivalence_skipped "firmware-in-the-loop tests need ${_loop_missing}")
  return()
endif()

echorig_add_gtest(test_hil_loop
  SOURCES test_hil_loop_equivalence.cpp
  LIBS echorig_hil_loop_support echorig::lcmtypes
  LABELS hil
  TIMEOUT 120)
target_compile_definitions(test_hil_loop PRIVATE
  ECHORIG_SIM_EXE="$<TARGET_FILE:echorig-sim>"
  ECHORIG_CONTROLLER_EXE="$<TARGET_FILE:echorig-controller>"
  ECHORIG_HIL_EXE="$<TARGET_FILE:echorig-hil>"
  ECHORIG_AVR_EXE="$<TARGET_FILE:echorig-avr>"
  ECHORIG_FW_ELF="${ECHORIG_FW_ELF}"
  ECHORIG_SCENARIO_DIR="${ECHORIG_SOURCE_DIR}/scenarios")
add_dependencies(test_hil_loop echorig-sim echorig-controller echorig-hil echorig-avr)
if(TARGET echorig_fw_avr)
  add_dependencies(test_hil_loop echorig_fw_avr)
endif()

# The whole rig closed-loop through `echorig run`: firmware == native byte for
# byte, and a stalled controller side changes nothing (ports 17960-17969).
echorig_add_gtest(test_hil_closed_loop
  SOURCES test_hil_closed_loop.cpp
  LIBS echorig_hil_loop_support echorig::lcmtypes PkgConfig::LCM
  LABELS hil
  TIMEOUT 300)
target_compile_definitions(test_hil_closed_loop PRIVATE
  ECHORIG_RUN_EXE="$<TARGET_FILE:echorig>"
  ECHORIG_FW_ELF="${ECHORIG_FW_ELF}")
add_dependencies(test_hil_closed_loop echorig echorig-sim echorig-controller echorig-hil
                 echorig-avr)
if(TARGET echorig_fw_avr)
  add_dependencies(test_hil_closed_loop echorig_fw_avr)
endif()
