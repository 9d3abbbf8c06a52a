# echorig-hil tests: the link logic against the real firmware on a fake
# board (unit), and the executable over pseudo-terminals (integration / hil).
if(NOT TARGET echorig_hil_adapter_core)
  return()
endif()
# The real firmware (fw_app, HIL mode) on the firmware tests' fake board,
# as the adapter tests' MCU.
add_library(echorig_hil_test_firmware STATIC
  firmware_mcu.cpp ${ECHORIG_SOURCE_DIR}/tests/hil/firmware/fake_board.cpp)
target_include_directories(echorig_hil_test_firmware PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR} ${ECHORIG_SOURCE_DIR}/tests/hil/firmware)
target_link_libraries(echorig_hil_test_firmware
  PUBLIC echorig_fw_app_hil echorig::hil_protocol
  PRIVATE echorig::warnings)

echorig_add_gtest(test_hil_adapter_core
  SOURCES test_adapter_core.cpp
  LIBS echorig::hil_adapter_core echorig_hil_test_firmware echorig::control
       echorig::control_config
  LABELS unit)

echorig_add_gtest(test_hil_adapter_options
  SOURCES test_adapter_options.cpp
  LIBS echorig::hil_adapter_options
  LABELS unit)

add_library(echorig_hil_test_support STATIC pty_support.cpp)
target_include_directories(echorig_hil_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(echorig_hil_test_support
  PUBLIC echorig_hil_test_firmware echorig::hil_protocol echorig::control Threads::Threads
  PRIVATE echorig::warnings)

# echorig-hil as a process over a pty, the test playing the sim, the firmware
# (on the fake board) on the other end.
echorig_add_gtest(test_hil_adapter_pty
  SOURCES test_adapter_pty.cpp
  LIBS echorig_hil_test_support echorig::hil_adapter_core echorig::test_lcm_bridge
       echorig::control_config PkgConfig::LCM
  LABELS integration
  TIMEOUT 120)
target_compile_definitions(test_hil_adapter_pty PRIVATE
  ECHORIG_HIL_EXE="$<TARGET_FILE:echorig-hil>")
add_dependencies(test_hil_adapter_pty echorig-hil)
target_compile_options(test_hil_adapter_pty PRIVATE ${ECHORIG_HIL_NO_VPTR})

echorig_add_gtest(test_hil_adapter_cli
  SOURCES test_adapter_cli.cpp
  LIBS echorig_hil_test_support
  LABELS unit)
target_compile_definitions(test_hil_adapter_cli PRIVATE
  ECHORIG_HIL_EXE="$<TARGET_FILE:echorig-hil>")
add_dependencies(test_hil_adapter_cli echorig-hil)

# sim + adapter + host firmware as three processes, over a relayed pty cable.
if(TARGET echorig-sim AND TARGET echorig-fw-host)
  echorig_add_gtest(test_hil_e2e
    SOURCES test_hil_e2e.cpp
    LIBS echorig_hil_test_support echorig::hil_adapter_core echorig::test_lcm_bridge PkgConfig::LCM
    LABELS integration
    TIMEOUT 300)
  target_compile_definitions(test_hil_e2e PRIVATE
    ECHORIG_HIL_EXE="$<TARGET_FILE:echorig-hil>"
    ECHORIG_SIM_EXE="$<TARGET_FILE:echorig-sim>"
    ECHORIG_FW_HOST_EXE="$<TARGET_FILE:echorig-fw-host>")
  add_dependencies(test_hil_e2e echorig-hil echorig-sim echorig-fw-host)
  target_compile_options(test_hil_e2e PRIVATE ${ECHORIG_HIL_NO_VPTR})
else()
  message(STATUS "echorig-sim or echorig-fw-host missing: test_hil_e2e not built")
endif()
