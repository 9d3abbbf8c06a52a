# echorig-avr: the emulated ATmega162 board (simavr + echorig's ATmega162
# core). Built when ECHORIG_AVR_EMU is AUTO (and libsimavr-dev + libelf-dev
# are found) or ON (then they are required).
#
# Exported for other components (cache INTERNAL):
#   ECHORIG_AVR_EMU_AVAILABLE  ON/OFF
#   ECHORIG_AVR_EMU_MISSING    what is missing when OFF
#   ECHORIG_AVR_TESTFW_AVAILABLE / ECHORIG_AVR_TESTFW_DIR  the test firmwares
# and the targets echorig-avr (executable), echorig::avr (library: the core,
# the Board class, the pty bridge), echorig::avr_options (the command line),
# echorig::avr_emulator (the emulator loop) and echorig_avr_testfw.
set(ECHORIG_AVR_EMU_AVAILABLE OFF CACHE INTERNAL "")
set(ECHORIG_AVR_EMU_MISSING "" CACHE INTERNAL "")
set(ECHORIG_AVR_TESTFW_AVAILABLE OFF CACHE INTERNAL "")

if(ECHORIG_AVR_EMU STREQUAL "OFF")
  set(ECHORIG_AVR_EMU_MISSING "ECHORIG_AVR_EMU=OFF" CACHE INTERNAL "")
  return()
endif()

pkg_check_modules(SIMAVR QUIET IMPORTED_TARGET simavr)
pkg_check_modules(LIBELF QUIET IMPORTED_TARGET libelf)
set(_missing "")
if(NOT SIMAVR_FOUND)
  list(APPEND _missing "simavr (Debian: libsimavr-dev)")
endif()
if(NOT LIBELF_FOUND)
  list(APPEND _missing "libelf (Debian: libelf-dev)")
endif()
if(_missing)
  string(JOIN ", " _missing_text ${_missing})
  if(ECHORIG_AVR_EMU STREQUAL "ON")
    message(FATAL_ERROR "ECHORIG_AVR_EMU=ON but missing: ${_missing_text}")
  endif()
  message(STATUS "echorig-avr not built: missing ${_missing_text}")
  set(ECHORIG_AVR_EMU_MISSING "${_missing_text}" CACHE INTERNAL "")
  return()
endif()

add_library(echorig_avr STATIC m162_core.c board.cpp pty_bridge.cpp)
add_library(echorig::avr ALIAS echorig_avr)
target_include_directories(echorig_avr PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# simavr's headers are third-party: imported targets' include dirs are
# SYSTEM, so their warnings stay out of ours.
target_link_libraries(echorig_avr PUBLIC PkgConfig::SIMAVR PkgConfig::LIBELF
                      PRIVATE echorig::warnings)

# The command line of echorig-avr (flag parsing and checks only).
add_library(echorig_avr_options STATIC avr_options.cpp)
add_library(echorig::avr_options ALIAS echorig_avr_options)
target_include_directories(echorig_avr_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(echorig_avr_options PUBLIC echorig_avr
                      PRIVATE CLI11::CLI11 echorig::bridge echorig::warnings)

# The emulator loop: board + pty bridge + pacing + AVR_PINS on LCM.
add_library(echorig_avr_emulator STATIC emulator.cpp)
add_library(echorig::avr_emulator ALIAS echorig_avr_emulator)
target_include_directories(echorig_avr_emulator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${ECHORIG_SOURCE_DIR}/include)
target_link_libraries(echorig_avr_emulator PUBLIC echorig_avr_options
                      PRIVATE echorig_avr echorig::bridge nlohmann_json::nlohmann_json
                              echorig::warnings)

# echorig-avr itself: a thin main.
add_executable(echorig-avr main.cpp)
target_link_libraries(echorig-avr PRIVATE echorig_avr_emulator echorig_avr_options
                      echorig::warnings)
set(ECHORIG_AVR_EMU_AVAILABLE ON CACHE INTERNAL "")

# The robot's devices on the pins (pure logic, no simavr): SRF05, compass
# serial output, encoder pulses, PWM timing.
add_library(echorig_avr_devices STATIC devices.cpp)
add_library(echorig::avr_devices ALIAS echorig_avr_devices)
target_include_directories(echorig_avr_devices PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(echorig_avr_devices PRIVATE echorig::warnings)

# The co-simulation: robot-mode firmware + World at pin level, one process.
add_library(echorig_avr_cosim STATIC cosim.cpp)
add_library(echorig::avr_cosim ALIAS echorig_avr_cosim)
target_include_directories(echorig_avr_cosim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(echorig_avr_cosim
  PUBLIC echorig_avr echorig_avr_devices echorig::core echorig::report
  PRIVATE echorig::bridge echorig::control_config echorig::control echorig::hil_protocol
          echorig::warnings)

# echorig-cosim: its command line and a thin main.
add_library(echorig_avr_cosim_app STATIC cosim_app.cpp)
target_include_directories(echorig_avr_cosim_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(echorig_avr_cosim_app
  PUBLIC echorig_avr_devices
  PRIVATE echorig_avr_cosim echorig::scenario echorig::report CLI11::CLI11 PkgConfig::LCM
          echorig::warnings)
add_executable(echorig-cosim cosim_main.cpp)
target_link_libraries(echorig-cosim PRIVATE echorig_avr_cosim_app echorig::warnings)

# ---------------------------------------------------------------- test firmwares
# Small ATmega162 programs for the emulator's own tests and benchmarks,
# built with avr-gcc at the echorig firmware's clock (hil/firmware).
find_program(ECHORIG_AVR_GCC avr-gcc)
if(NOT ECHORIG_AVR_GCC)
  set(ECHORIG_AVR_EMU_MISSING "avr-gcc (Debian: gcc-avr, avr-libc) for the test firmwares"
      CACHE INTERNAL "")
  message(STATUS "echorig-avr test firmwares not built: avr-gcc not found")
  return()
endif()
if(DEFINED ECHORIG_FW_F_CPU AND ECHORIG_FW_F_CPU)
  set(_fcpu ${ECHORIG_FW_F_CPU})
else()
  set(_fcpu 14745600)
endif()
set(_tfw_dir ${CMAKE_CURRENT_BINARY_DIR}/testfw)
set(ECHORIG_AVR_TESTFW_DIR ${_tfw_dir} CACHE INTERNAL "")
set(ECHORIG_AVR_TESTFW_F_CPU ${_fcpu} CACHE INTERNAL "")
set(_tfw_outputs "")
# echorig_avr_testfw(<name> <source> <mcu> [extra flags...])
function(echorig_avr_testfw name src mcu)
  set(out ${_tfw_dir}/${name}.elf)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_tfw_dir}
    COMMAND ${ECHORIG_AVR_GCC} -mmcu=${mcu} -DF_CPU=${_fcpu}UL -Os -std=gnu99
            -Wall -Wextra -I/usr/include/simavr/avr ${ARGN}
            -o ${out} ${CMAKE_CURRENT_SOURCE_DIR}/testfw/${src}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/testfw/${src}
            ${CMAKE_CURRENT_SOURCE_DIR}/testfw/testfw.h
            ${CMAKE_CURRENT_SOURCE_DIR}/testfw/pwm_table.h
    COMMENT "avr-gcc ${name}.elf (${mcu})"
    VERBATIM)
  set(_tfw_outputs ${_tfw_outputs} ${out} PARENT_SCOPE)
endfunction()
echorig_avr_testfw(uart_echo uart_echo.c atmega162 -DTESTFW_MMCU=1)
echorig_avr_testfw(uart_echo_8e2 uart_echo.c atmega162 -DTESTFW_UBRR=383
                   -DTESTFW_UCSRC=0xAE)
echorig_avr_testfw(ursel_read ursel_read.c atmega162 -DTESTFW_UBRR=383
                   -DTESTFW_UCSRC=0xAE)
echorig_avr_testfw(pwm pwm.c atmega162)
echorig_avr_testfw(wdt wdt.c atmega162)
echorig_avr_testfw(wdt_probe wdt_probe.c atmega162)
echorig_avr_testfw(eeprom eeprom.c atmega162)
echorig_avr_testfw(busy busy.c atmega162)
echorig_avr_testfw(crash crash.c atmega162)
# The same echo program built for other chips: must be refused.
echorig_avr_testfw(wrong_m328p uart_echo.c atmega328p -DTESTFW_OTHER_MCU=1)
echorig_avr_testfw(wrong_m32 uart_echo.c atmega32 -DTESTFW_OTHER_MCU=1)
echorig_avr_testfw(wrong_mmcu busy.c atmega162 -DTESTFW_MMCU_NAME="atmega164")
add_custom_target(echorig_avr_testfw ALL DEPENDS ${_tfw_outputs})
set(ECHORIG_AVR_TESTFW_AVAILABLE ON CACHE INTERNAL "")
