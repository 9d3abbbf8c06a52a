# echorig-hil: serial <-> LCM adapter. The link logic is a pure library
# (echorig::hil_adapter_core, no I/O) so tests can drive it directly; the
# termios helpers are a second small library shared with the tests.
add_library(echorig_hil_adapter_core STATIC src/adapter_core.cpp)
add_library(echorig::hil_adapter_core ALIAS echorig_hil_adapter_core)
target_include_directories(echorig_hil_adapter_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(echorig_hil_adapter_core
  PUBLIC echorig::hil_protocol echorig::control_config echorig::bridge
  PRIVATE echorig::warnings)

add_library(echorig_hil_serial STATIC src/serial_port.cpp)
add_library(echorig::hil_serial ALIAS echorig_hil_serial)
target_include_directories(echorig_hil_serial PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(echorig_hil_serial PRIVATE echorig::warnings)

# The command line of echorig-hil (pure: parsing and checks only).
add_library(echorig_hil_adapter_options STATIC src/adapter_options.cpp)
add_library(echorig::hil_adapter_options ALIAS echorig_hil_adapter_options)
target_include_directories(echorig_hil_adapter_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(echorig_hil_adapter_options
  PRIVATE echorig::hil_serial echorig::bridge CLI11::CLI11 echorig::warnings)

# The adapter's poll loop: serial device <-> AdapterCore <-> LCM.
add_library(echorig_hil_adapter_loop STATIC src/adapter_loop.cpp)
add_library(echorig::hil_adapter_loop ALIAS echorig_hil_adapter_loop)
target_include_directories(echorig_hil_adapter_loop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(echorig_hil_adapter_loop
  PUBLIC echorig::hil_adapter_options
  PRIVATE echorig::hil_adapter_core echorig::hil_serial echorig::bridge
          echorig::scenario echorig::control_config PkgConfig::LCM echorig::warnings)

# echorig-hil itself: a thin main.
add_executable(echorig-hil src/main.cpp)
target_link_libraries(echorig-hil PRIVATE
  echorig::hil_adapter_loop echorig::hil_adapter_options echorig::warnings)

# LCM 1.3.1's lcm-cpp-impl.hpp fails UBSan's vptr check on every typed
# subscription callback (a library bug, not ours): in sanitizer builds, turn
# that one check off for the targets that include lcm-cpp.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*undefined")
  set(ECHORIG_HIL_NO_VPTR -fno-sanitize=vptr CACHE INTERNAL "")
else()
  set(ECHORIG_HIL_NO_VPTR "" CACHE INTERNAL "")
endif()
target_compile_options(echorig_hil_adapter_loop PRIVATE ${ECHORIG_HIL_NO_VPTR})
