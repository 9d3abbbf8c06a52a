echorig_add_gtest(test_hil_protocol
  SOURCES test_protocol.cpp
  LIBS echorig::hil_protocol
  LABELS unit)
# The layout tables against the documented field-by-field body layouts.
echorig_add_gtest(test_hil_protocol_layout
  SOURCES test_layout.cpp
  LIBS echorig::hil_protocol
  LABELS unit)
echorig_add_gtest(test_hil_protocol_fuzz
  SOURCES test_fuzz.cpp
  LIBS echorig::hil_protocol
  LABELS unit
  TIMEOUT 300)

# The codec must stay portable: compile it for the ATmega162 when avr-gcc is
# installed (warnings are errors here: the firmware links this very source).
find_program(ECHORIG_AVR_GCC avr-gcc)
if(ECHORIG_AVR_GCC)
  add_test(NAME hil_protocol_builds_for_atmega162
    COMMAND ${ECHORIG_AVR_GCC} -mmcu=atmega162 -Os -std=c99
      -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Werror
      -I${ECHORIG_HIL_PROTOCOL_INCLUDE_DIR} -I${ECHORIG_SOURCE_DIR}/include
      -c ${ECHORIG_HIL_PROTOCOL_SOURCES}
      -o ${CMAKE_CURRENT_BINARY_DIR}/protocol_atmega162.o)
  set_tests_properties(hil_protocol_builds_for_atmega162 PROPERTIES
    LABELS unit TIMEOUT 60)
else()
  message(STATUS "avr-gcc not found: hil_protocol_builds_for_atmega162 not run")
  echorig_hil_missing_test(hil_protocol_builds_for_atmega162
    "the codec's ATmega162 build needs avr-gcc (gcc-avr)")
endif()

# The fast (table-free, byte-wise) CRC, the one-pass encoder and the
# decoder's running CRC against bitwise / two-pass references.
echorig_add_gtest(test_hil_protocol_crc
  SOURCES test_crc_fast.cpp
  LIBS echorig::hil_protocol
  LABELS unit)
