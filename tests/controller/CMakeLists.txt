# echorig-controller as a real process on a private LCM URL (ports
# 17650-17699), fed by an in-test LCM peer.
if(TARGET echorig-controller)
  echorig_add_gtest(test_controller_process
    SOURCES test_controller_process.cpp
    LIBS echorig::control_config echorig::test_lcm_bridge echorig::sim_node echorig::lcmtypes PkgConfig::LCM
    LABELS integration
    TIMEOUT 60)
  target_compile_definitions(test_controller_process PRIVATE
    ECHORIG_CONTROLLER_EXE="$<TARGET_FILE:echorig-controller>")
  add_dependencies(test_controller_process echorig-controller)
  target_include_directories(test_controller_process PRIVATE "${ECHORIG_SOURCE_DIR}/tests/support")
endif()
