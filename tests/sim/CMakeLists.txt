# echorig-sim as a real process over LCM (ports 17600-17649).
echorig_add_gtest(test_sim_process
  SOURCES test_sim_process.cpp
  LIBS echorig::test_lcm_bridge PkgConfig::LCM
  LABELS integration
  TIMEOUT 120)
target_compile_definitions(test_sim_process PRIVATE
  ECHORIG_SIM_EXE="$<TARGET_FILE:echorig-sim>")
add_dependencies(test_sim_process echorig-sim)
target_include_directories(test_sim_process PRIVATE "${ECHORIG_SOURCE_DIR}/tests/support")

# SimNode + ControllerNode in-process: fake bus, fake clock.
echorig_add_gtest(test_sim_node
  SOURCES test_sim_node.cpp
  LIBS echorig::sim_node echorig::controller_node
  LABELS unit)
