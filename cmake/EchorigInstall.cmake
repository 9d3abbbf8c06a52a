# The installed layout and the CMake package (`cmake --install BUILD --prefix P`):
#
#   P/bin/echorig, echorig-view           the runner, the replay page writer
#   P/bin/echorig-spy                     lcm-spy on echorig's types (scripts/spy)
#   P/libexec/echorig/echorig-*           the programs it starts
#   P/include/echorig/*.hpp, echorig_*.h  generated C++ / C message types
#   P/include/echorig/control/wallfollow.h + P/lib/libechorig_control.a
#   P/lib/libechorig_lcmtypes_c.a         the C bindings' code
#   P/lib/cmake/echorig/                  find_package(echorig CONFIG)
#   P/share/echorig/lcm_types/*.lcm       the type definitions (other languages)
#   P/share/echorig/scenarios/*.yaml      the example scenarios
#   P/share/echorig/firmware/             the ATmega162 .elf/.hex, when built
#
# Included at the end of the top-level CMakeLists.txt, when every target exists.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(ECHORIG_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/echorig")
# Where `echorig` looks for its siblings when installed (relative to bin/).
set(ECHORIG_INSTALL_LIBEXECDIR "${CMAKE_INSTALL_LIBEXECDIR}/echorig")

function(echorig_install_programs)
  foreach(prog echorig echorig-view)
    if(TARGET ${prog})
      install(TARGETS ${prog} RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
    endif()
  endforeach()
  foreach(prog echorig-sim echorig-controller echorig-hil echorig-avr echorig-cosim echorig-fw-host)
    if(TARGET ${prog})
      install(TARGETS ${prog} RUNTIME DESTINATION "${ECHORIG_INSTALL_LIBEXECDIR}")
    endif()
  endforeach()
  # lcm-spy on our types (it finds share/echorig/lcm_types next to bin/).
  install(PROGRAMS "${ECHORIG_SOURCE_DIR}/scripts/spy" DESTINATION "${CMAKE_INSTALL_BINDIR}"
    RENAME echorig-spy)
  if(ECHORIG_FW_AVAILABLE)
    string(REGEX REPLACE "[.]elf$" ".hex" robot_hex "${ECHORIG_FW_ROBOT_ELF}")
    install(FILES "${ECHORIG_FW_ELF}" "${ECHORIG_FW_HEX}" "${ECHORIG_FW_ROBOT_ELF}"
      "${robot_hex}"
      DESTINATION "${CMAKE_INSTALL_DATADIR}/echorig/firmware")
  endif()
  file(GLOB lcm_files "${ECHORIG_SOURCE_DIR}/lcm_types/*.lcm")
  install(FILES ${lcm_files} DESTINATION "${CMAKE_INSTALL_DATADIR}/echorig/lcm_types")
  file(GLOB scenario_files "${ECHORIG_SOURCE_DIR}/scenarios/*.yaml")
  install(FILES ${scenario_files} DESTINATION "${CMAKE_INSTALL_DATADIR}/echorig/scenarios")
endfunction()

# The libraries an outside project links: echorig::lcm_types (C++ headers),
# echorig::lcm_types_c (C bindings) and echorig::control (the C core).
function(echorig_install_libraries)
  set_target_properties(echorig_lcmtypes PROPERTIES EXPORT_NAME lcm_types)
  set_target_properties(echorig_lcmtypes_c PROPERTIES EXPORT_NAME lcm_types_c)
  set_target_properties(echorig_control PROPERTIES EXPORT_NAME control)
  install(TARGETS echorig_lcmtypes echorig_lcmtypes_c echorig_control
    EXPORT echorigTargets
    ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    INCLUDES DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
  get_target_property(cpp_headers echorig_lcmtypes ECHORIG_LCM_HEADERS)
  get_target_property(c_headers echorig_lcmtypes_c ECHORIG_LCM_HEADERS)
  install(FILES ${cpp_headers} ${c_headers}
    DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/echorig")
  install(FILES "${ECHORIG_SOURCE_DIR}/include/echorig/control/wallfollow.h"
    DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/echorig/control")
  install(EXPORT echorigTargets NAMESPACE echorig::
    DESTINATION "${ECHORIG_INSTALL_CMAKEDIR}")
  configure_package_config_file("${ECHORIG_SOURCE_DIR}/cmake/echorigConfig.cmake.in"
    "${PROJECT_BINARY_DIR}/echorigConfig.cmake"
    INSTALL_DESTINATION "${ECHORIG_INSTALL_CMAKEDIR}"
    PATH_VARS CMAKE_INSTALL_DATADIR CMAKE_INSTALL_BINDIR)
  # 0.x: a minor release may change the message types (mission_t.TYPES_VERSION).
  write_basic_package_version_file("${PROJECT_BINARY_DIR}/echorigConfigVersion.cmake"
    VERSION "${PROJECT_VERSION}" COMPATIBILITY SameMinorVersion)
  install(FILES "${PROJECT_BINARY_DIR}/echorigConfig.cmake"
    "${PROJECT_BINARY_DIR}/echorigConfigVersion.cmake"
    DESTINATION "${ECHORIG_INSTALL_CMAKEDIR}")
endfunction()

echorig_install_programs()
echorig_install_libraries()
