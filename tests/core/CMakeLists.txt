# Unit tests of the pure core (models, geometry, Box2D world).
echorig_add_gtest(test_core_geometry SOURCES test_geometry.cpp LIBS echorig::core LABELS unit)
echorig_add_gtest(test_core_models SOURCES test_models.cpp LIBS echorig::core LABELS unit)
echorig_add_gtest(test_core_world SOURCES test_world.cpp LIBS echorig::core LABELS unit)
echorig_add_gtest(test_core_sonar_echo SOURCES test_sonar_echo.cpp LIBS echorig::core LABELS unit)
echorig_add_gtest(test_core_sonar_echo_world SOURCES test_sonar_echo_world.cpp LIBS echorig::core echorig::control_config LABELS unit)
# The split ray test is internal to the core (src/core/box2d_ray.hpp) and is
# checked against Box2D itself.
echorig_add_gtest(test_core_box2d_ray SOURCES test_box2d_ray.cpp LIBS echorig::core box2d::box2d LABELS unit)
target_include_directories(test_core_box2d_ray PRIVATE ${ECHORIG_SOURCE_DIR}/src/core)
