# The bridge: codec, layouts, assembler (pure, in-process).
echorig_add_gtest(test_bridge_codec
  SOURCES test_bridge_codec.cpp
  LIBS echorig::bridge
  LABELS unit)
echorig_add_gtest(test_lcm_bridge
  SOURCES test_lcm_bridge.cpp
  LIBS echorig::test_lcm_bridge
  LABELS unit)
# Bounded LCM fuzz of every decoder and of both nodes (fixed seed), and the
# worst cases through a real subscription (private port 18400-18499).
echorig_add_gtest(test_lcm_fuzz
  SOURCES test_lcm_fuzz.cpp
  LIBS echorig::sim_node echorig::controller_node PkgConfig::LCM
  LABELS unit
  TIMEOUT 300)
target_include_directories(test_lcm_fuzz PRIVATE "${ECHORIG_SOURCE_DIR}/tests/sim")

# The one-bridge rule, checked on the sources (no build needed).
add_test(NAME bridge.only_the_bridge_knows_lcm_types
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_one_bridge.sh ${ECHORIG_SOURCE_DIR})
set_tests_properties(bridge.only_the_bridge_knows_lcm_types PROPERTIES LABELS unit)
