# echorig ATmega162 firmware (hil/firmware/, see README.md).
#
# Host part (always): the portable firmware (fw_app, SRF05 schedule, compass
# parser) as static libraries for the tests, and echorig-fw-host, the
# firmware on the POSIX board (serial link = a pty or serial device).
# AVR part (ECHORIG_FIRMWARE = AUTO and avr-gcc found, or ON): the avr/
# sub-project as an ExternalProject with the avr-gcc toolchain file, so no
# AVR flag ever reaches the host build. Exported for other components:
#   ECHORIG_FW_ELF, ECHORIG_FW_HEX, ECHORIG_FW_ROBOT_ELF, ECHORIG_FW_HANG_ELF,
#   ECHORIG_FW_ROBOT_OFFSETS
#   (cache INTERNAL paths), ECHORIG_FW_TEST_HANG_TICK, ECHORIG_FW_F_CPU,
#   ECHORIG_FW_AVAILABLE (ON/OFF), ECHORIG_FW_MISSING (why not) and the target
#   echorig_fw_avr (add_dependencies on it).

# ---------------------------------------------------------------- host
if(TARGET echorig::control)
  set(_fw_control echorig::control)
elseif(TARGET echorig_control)
  set(_fw_control echorig_control)
else()
  # src/control has no library target yet: compile the core ourselves.
  add_library(echorig_fw_wallfollow STATIC ${ECHORIG_SOURCE_DIR}/src/control/wallfollow.c)
  target_include_directories(echorig_fw_wallfollow PUBLIC ${ECHORIG_SOURCE_DIR}/include)
  set(_fw_control echorig_fw_wallfollow)
endif()

add_library(echorig_fw_portable STATIC src/fw_sonar.c src/fw_compass.c)
target_include_directories(echorig_fw_portable PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${ECHORIG_SOURCE_DIR}/include)
target_link_libraries(echorig_fw_portable PRIVATE echorig::warnings)

# fw_app in HIL mode and in robot mode; the board is chosen at link time
# (board_posix.c for the executable, the tests' fake board for the tests).
foreach(_mode hil robot)
  add_library(echorig_fw_app_${_mode} STATIC src/fw_app.c)
  target_link_libraries(echorig_fw_app_${_mode}
    PUBLIC echorig_fw_portable echorig::hil_protocol ${_fw_control}
    PRIVATE echorig::warnings)
endforeach()
target_compile_definitions(echorig_fw_app_robot PUBLIC ECHORIG_FW_ROBOT=1)

add_executable(echorig-fw-host src/main_posix.c src/board_posix.c)
target_link_libraries(echorig-fw-host PRIVATE echorig_fw_app_hil echorig::warnings)

# ---------------------------------------------------------------- AVR
set(ECHORIG_FW_AVAILABLE OFF CACHE INTERNAL "")
set(ECHORIG_FW_MISSING "" CACHE INTERNAL "")
set(_fw_dir ${CMAKE_CURRENT_BINARY_DIR}/avr)
set(ECHORIG_FW_TEST_HANG_TICK 50 CACHE INTERNAL "SENSOR tick at which echorig-fw-test-hang.elf hangs")
set(ECHORIG_FW_F_CPU 14745600 CACHE INTERNAL "firmware clock, Hz")
set(ECHORIG_FW_ELF ${_fw_dir}/echorig-fw.elf CACHE INTERNAL "HIL-mode firmware ELF")
set(ECHORIG_FW_HEX ${_fw_dir}/echorig-fw.hex CACHE INTERNAL "HIL-mode firmware Intel hex")
set(ECHORIG_FW_ROBOT_ELF ${_fw_dir}/echorig-fw-robot.elf CACHE INTERNAL "robot-mode firmware ELF")
set(ECHORIG_FW_ROBOT_OFFSETS ${_fw_dir}/echorig-fw-robot.offsets.txt CACHE INTERNAL
    "robot mode's fw_app_t offsets (robot_offsets.c) for the pin tests")
set(ECHORIG_FW_HANG_ELF ${_fw_dir}/echorig-fw-test-hang.elf CACHE INTERNAL "test-hang firmware ELF")

string(TOUPPER "${ECHORIG_FIRMWARE}" _fw_opt)
if(_fw_opt STREQUAL "OFF")
  set(ECHORIG_FW_MISSING "firmware build disabled (ECHORIG_FIRMWARE=OFF)" CACHE INTERNAL "")
else()
  find_program(ECHORIG_AVR_GCC avr-gcc)
  find_program(ECHORIG_AVR_OBJCOPY avr-objcopy)
  find_program(ECHORIG_AVR_SIZE avr-size)
  find_file(ECHORIG_AVR_IOM162 avr/iom162.h PATHS /usr/lib/avr/include NO_DEFAULT_PATH)
  if(ECHORIG_AVR_GCC AND ECHORIG_AVR_OBJCOPY AND ECHORIG_AVR_SIZE AND ECHORIG_AVR_IOM162)
    include(ExternalProject)
    ExternalProject_Add(echorig_fw_avr
      SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/avr
      BINARY_DIR ${_fw_dir}
      CMAKE_ARGS
        -DCMAKE_TOOLCHAIN_FILE=${CMAKE_CURRENT_SOURCE_DIR}/cmake/avr-gcc.cmake
        -DCMAKE_BUILD_TYPE=MinSizeRel
        -DECHORIG_SOURCE_DIR=${ECHORIG_SOURCE_DIR}
        -DECHORIG_FW_TEST_HANG_TICK=${ECHORIG_FW_TEST_HANG_TICK}
      INSTALL_COMMAND ""
      BUILD_ALWAYS ON
      BUILD_BYPRODUCTS ${ECHORIG_FW_ELF} ${ECHORIG_FW_HEX} ${ECHORIG_FW_ROBOT_ELF}
                       ${ECHORIG_FW_ROBOT_OFFSETS}
                       ${ECHORIG_FW_HANG_ELF}
      USES_TERMINAL_BUILD ON)
    set(ECHORIG_FW_AVAILABLE ON CACHE INTERNAL "")
    set_property(GLOBAL PROPERTY ECHORIG_FW_ELF ${ECHORIG_FW_ELF})
    message(STATUS "echorig firmware: avr-gcc ${ECHORIG_AVR_GCC}; ELF -> ${ECHORIG_FW_ELF}")
  else()
    set(_why "")
    foreach(_t ECHORIG_AVR_GCC ECHORIG_AVR_OBJCOPY ECHORIG_AVR_SIZE ECHORIG_AVR_IOM162)
      if(NOT ${_t})
        string(REPLACE "ECHORIG_AVR_" "" _n ${_t})
        string(TOLOWER ${_n} _n)
        list(APPEND _why ${_n})
      endif()
    endforeach()
    string(REPLACE ";" ", " _why "${_why}")
    set(ECHORIG_FW_MISSING "avr toolchain missing (${_why}: install gcc-avr binutils-avr avr-libc)" CACHE INTERNAL "")
    if(_fw_opt STREQUAL "ON")
      message(FATAL_ERROR "ECHORIG_FIRMWARE=ON but ${ECHORIG_FW_MISSING}")
    endif()
    message(STATUS "echorig firmware: not built: ${ECHORIG_FW_MISSING}")
  endif()
endif()
