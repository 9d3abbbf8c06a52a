# Test-only helpers. echorig::test_lcm_bridge: lcm-gen messages <-> the
# bridge's structs (lcm_bridge.hpp), for tests that speak lcm-gen types to a
# process under test; product code only knows echorig::bridge.
add_library(echorig_test_lcm_bridge STATIC lcm_bridge.cpp)
add_library(echorig::test_lcm_bridge ALIAS echorig_test_lcm_bridge)
target_include_directories(echorig_test_lcm_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(echorig_test_lcm_bridge
  PUBLIC echorig::bridge echorig::lcmtypes
  PRIVATE echorig::warnings)
