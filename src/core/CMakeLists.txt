# echorig_core: the pure simulation core (models + Box2D world). No LCM, no
# clocks, no files.
add_library(echorig_core STATIC
  geometry.cpp
  scenario_defaults.cpp
  kinematics.cpp
  servo.cpp
  encoders.cpp
  compass.cpp
  sonar.cpp
  sonar_echo.cpp
  world.cpp
  box2d_ray.cpp
)
add_library(echorig::core ALIAS echorig_core)
target_include_directories(echorig_core PUBLIC ${ECHORIG_SOURCE_DIR}/include)
target_link_libraries(echorig_core
  PRIVATE box2d::box2d echorig::warnings)
set_target_properties(echorig_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
