# The ATmega162 firmware, cross-compiled with avr-gcc. Configured by the
# host build as an ExternalProject with cmake/avr-gcc.cmake as toolchain, so
# the host build stays clean. Produces (in this binary dir):
#   echorig-fw.elf / .hex              HIL mode (sensors from SENSOR frames)
#   echorig-fw-robot.elf / .hex        robot mode (SRF05 + compass + encoders)
#   echorig-fw-test-hang.elf           HIL mode test build: hangs at SENSOR
#                                      tick ECHORIG_FW_TEST_HANG_TICK
# and a <name>.size.txt report per elf; the link FAILS if flash > 16 KB or
# static RAM (.data + .bss + .noinit) > 700 B.
cmake_minimum_required(VERSION 3.22)
project(echorig_firmware C)

if(NOT ECHORIG_SOURCE_DIR)
  get_filename_component(ECHORIG_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../../.." ABSOLUTE)
endif()
set(FW_DIR "${ECHORIG_SOURCE_DIR}/hil/firmware")
if(NOT DEFINED ECHORIG_FW_TEST_HANG_TICK)
  set(ECHORIG_FW_TEST_HANG_TICK 50)
endif()
set(FW_FLASH_MAX 16384)
set(FW_FLASH_TARGET 12288)
set(FW_RAM_MAX 700)

set(FW_SOURCES
  ${FW_DIR}/src/main_avr.c
  ${FW_DIR}/src/fw_app.c
  ${FW_DIR}/src/fw_sonar.c
  ${FW_DIR}/src/fw_compass.c
  ${FW_DIR}/src/board_atmega162.c
  ${ECHORIG_SOURCE_DIR}/src/control/wallfollow.c
  ${ECHORIG_SOURCE_DIR}/hil/protocol/src/protocol.c)

find_path(SIMAVR_SECTION_DIR avr_mcu_section.h
  PATHS /usr/include/simavr/avr /usr/include/simavr NO_DEFAULT_PATH
  NO_CMAKE_FIND_ROOT_PATH)

function(fw_variant name)
  cmake_parse_arguments(V "" "" "DEFS" ${ARGN})
  add_executable(${name} ${FW_SOURCES})
  set_target_properties(${name} PROPERTIES SUFFIX ".elf"
    C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_include_directories(${name} PRIVATE
    ${FW_DIR}/include ${ECHORIG_SOURCE_DIR}/include
    ${ECHORIG_SOURCE_DIR}/hil/protocol/include)
  target_compile_definitions(${name} PRIVATE F_CPU=14745600UL ${V_DEFS})
  if(SIMAVR_SECTION_DIR)
    target_include_directories(${name} SYSTEM PRIVATE ${SIMAVR_SECTION_DIR})
    target_compile_definitions(${name} PRIVATE ECHORIG_FW_SIMAVR_SECTION=1)
    # keep simavr's .mmcu tag section (MCU name + F_CPU) through gc/LTO
    target_link_options(${name} PRIVATE
      -Wl,--undefined=_mmcu,--section-start=.mmcu=0x910000)
  endif()
  # -mstrict-X: X only as the hardware addresses with it (no emulated
  # X+offset access): smaller code, and no slower
  set(_opt -Os -flto -mcall-prologues -mrelax -mstrict-X -fno-tree-scev-cprop
      -fno-split-wide-types)
  target_compile_options(${name} PRIVATE -mmcu=atmega162 ${_opt}
    -ffunction-sections -fdata-sections
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
  target_link_options(${name} PRIVATE -mmcu=atmega162 ${_opt}
    -Wl,--gc-sections -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${name}.map)
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${AVR_OBJCOPY} -O ihex -j .text -j .data
            $<TARGET_FILE:${name}> ${CMAKE_CURRENT_BINARY_DIR}/${name}.hex
    COMMAND ${CMAKE_COMMAND} -DAVR_SIZE=${AVR_SIZE} -DELF=$<TARGET_FILE:${name}>
            -DFLASH_MAX=${FW_FLASH_MAX} -DRAM_MAX=${FW_RAM_MAX}
            -DFLASH_TARGET=${FW_FLASH_TARGET}
            -DREPORT=${CMAKE_CURRENT_BINARY_DIR}/${name}.size.txt
            -P ${FW_DIR}/cmake/fw_size_check.cmake
    BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/${name}.hex
               ${CMAKE_CURRENT_BINARY_DIR}/${name}.size.txt
    COMMENT "avr-objcopy + size budget check of ${name}.elf"
    VERBATIM)
endfunction()

fw_variant(echorig-fw)
# Robot mode's drivers leave no flash for the control core's point goal
# (about 2.7 KB): that build refuses goal = point (wf_params_check).
fw_variant(echorig-fw-robot DEFS ECHORIG_FW_ROBOT=1 WF_POINT_GOAL=0)
fw_variant(echorig-fw-test-hang DEFS ECHORIG_FW_TEST_HANG=${ECHORIG_FW_TEST_HANG_TICK})

# Robot mode's RAM layout for the emulator's pin tests (robot_offsets.c).
set(_off_s ${CMAKE_CURRENT_BINARY_DIR}/robot_offsets.s)
# fw_app_t's layout follows every header fw_app.h pulls in (the sonar and
# compass structs, the control core's, the protocol's).
file(GLOB _off_headers CONFIGURE_DEPENDS
  ${FW_DIR}/include/echorig/fw/*.h
  ${ECHORIG_SOURCE_DIR}/include/echorig/control/*.h
  ${ECHORIG_SOURCE_DIR}/hil/protocol/include/echorig/hil/*.h)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/echorig-fw-robot.offsets.txt
  COMMAND ${CMAKE_C_COMPILER} -mmcu=atmega162 -std=c99 -Os -S -DF_CPU=14745600UL
          -DECHORIG_FW_ROBOT=1 -DWF_POINT_GOAL=0
          -I${FW_DIR}/include -I${ECHORIG_SOURCE_DIR}/include
          -I${ECHORIG_SOURCE_DIR}/hil/protocol/include
          -o ${_off_s} ${CMAKE_CURRENT_SOURCE_DIR}/robot_offsets.c
  COMMAND ${CMAKE_COMMAND} -DASM=${_off_s}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/echorig-fw-robot.offsets.txt
          -P ${FW_DIR}/cmake/fw_offsets.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/robot_offsets.c ${FW_DIR}/cmake/fw_offsets.cmake
          ${_off_headers}
  COMMENT "robot-mode RAM offsets for the pin tests"
  VERBATIM)
add_custom_target(echorig-fw-robot-offsets ALL
  DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/echorig-fw-robot.offsets.txt)
