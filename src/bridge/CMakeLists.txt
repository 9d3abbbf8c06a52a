# echorig::bridge: the only code that knows lcm-gen types and channel names.
# Plain structs <-> LCM bytes, validated never-throwing decoders, channel
# constants, the LCM URL rule, run ids and the sensor TickAssembler. No
# socket, thread or clock.
add_library(echorig_bridge STATIC
  wire.cpp
  codec_run.cpp
  codec_mission.cpp
  codec_hil.cpp
  codec_any.cpp
  tick_assembler.cpp
  outbox.cpp)
add_library(echorig::bridge ALIAS echorig_bridge)
target_include_directories(echorig_bridge PUBLIC "${ECHORIG_SOURCE_DIR}/include")
target_link_libraries(echorig_bridge
  PUBLIC echorig::lcmtypes
  PRIVATE echorig::warnings)
set_target_properties(echorig_bridge PROPERTIES POSITION_INDEPENDENT_CODE ON)
