# cmake -DASM=<avr-gcc -S output> -DOUT=<text file> -P fw_offsets.cmake
# Turns each "off_NAME: .word N" of robot_offsets.c's assembly into a line
# "NAME N".
file(STRINGS "${ASM}" _lines)
set(_out "")
set(_name "")
foreach(_l IN LISTS _lines)
  if(_l MATCHES "^off_([A-Za-z0-9_]+):")
    set(_name "${CMAKE_MATCH_1}")
  elseif(_name AND _l MATCHES "^[ \t]*\\.(word|short)[ \t]+([0-9]+)")
    string(APPEND _out "${_name} ${CMAKE_MATCH_2}\n")
    set(_name "")
  endif()
endforeach()
if(_out STREQUAL "")
  message(FATAL_ERROR "fw_offsets.cmake: no offsets found in ${ASM}")
endif()
file(WRITE "${OUT}" "${_out}")
