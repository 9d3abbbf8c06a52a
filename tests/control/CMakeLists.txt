# Control core unit tests (hand-made sensor sequences) and the in-process
# closed loop (World + wf_step, no LCM).
echorig_add_gtest(test_control_core
  SOURCES test_wallfollow.cpp test_wallfollow_beyond.cpp test_params_bounds.cpp
  LIBS echorig::control
  LABELS unit)

echorig_add_gtest(test_control_config
  SOURCES test_core_io.cpp
  LIBS echorig::control_config
  LABELS unit)

# The core's arithmetic helpers (wallfollow.c included by arith_shim.c)
# against the arithmetic they replaced.
echorig_add_gtest(test_control_arith
  SOURCES test_wallfollow_arith.cpp arith_shim.c
  LIBS echorig::control
  LABELS unit)

# The very same core must compile for the ATmega162 (configure-time check).
find_program(ECHORIG_AVR_GCC avr-gcc)
if(ECHORIG_AVR_GCC)
  add_test(NAME control.avr_gcc_compiles_core
    COMMAND ${ECHORIG_AVR_GCC} -mmcu=atmega162 -Os -std=c99 -Wall -Wextra
            -Wpedantic -Wconversion -Wshadow -Werror
            -I${ECHORIG_SOURCE_DIR}/include
            -c ${ECHORIG_SOURCE_DIR}/src/control/wallfollow.c
            -o ${CMAKE_CURRENT_BINARY_DIR}/wallfollow.avrtest.o)
  set_tests_properties(control.avr_gcc_compiles_core PROPERTIES LABELS unit TIMEOUT 60)
endif()

# Closed loop in one process once the World exists.
if(TARGET echorig_core AND EXISTS ${ECHORIG_SOURCE_DIR}/src/core/world.cpp
   AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_closed_loop.cpp)
  echorig_add_gtest(test_control_closed_loop
    SOURCES test_closed_loop.cpp closed_loop.cpp
    LIBS echorig::control_config echorig::core
    LABELS unit
    TIMEOUT 300)
endif()

# The gain/unit sweep behind docs/paper-reproduction.md (not a test; build it
# explicitly: --target control_sweep).
if(TARGET echorig_core AND EXISTS ${ECHORIG_SOURCE_DIR}/src/core/world.cpp)
  add_executable(control_sweep EXCLUDE_FROM_ALL control_sweep.cpp closed_loop.cpp)
  target_link_libraries(control_sweep PRIVATE echorig::control_config echorig::core
                        echorig::warnings)
endif()

# The t_s = 2 s parameter sweep behind docs/paper-reproduction.md (not a test;
# build it explicitly: --target ts2_sweep).
if(TARGET echorig_core AND EXISTS ${ECHORIG_SOURCE_DIR}/src/core/world.cpp)
  add_executable(ts2_sweep EXCLUDE_FROM_ALL ts2_sweep.cpp closed_loop.cpp)
  target_link_libraries(ts2_sweep PRIVATE echorig::control_config echorig::core
                        echorig::warnings)
endif()

# The sped-up core against the core as it was (tests/control/reference/, the
# old wallfollow.c under the prefix wf_ref_): bit-identical outputs and states
# over millions of random steps and the closed-loop scenarios tick by tick;
# and against the core before the cycle-budget rework (reference/wallfollow_v2.c
# as wf_ref2_) with every feature beyond the paper, the point goal included.
if(TARGET echorig_core AND EXISTS ${ECHORIG_SOURCE_DIR}/src/core/world.cpp)
  echorig_add_gtest(test_control_equivalence
    SOURCES test_wallfollow_equivalence.cpp closed_loop.cpp reference/wallfollow_ref.c
            test_wallfollow_equivalence_v2.cpp reference/wallfollow_ref2.c
            test_wallfollow_split.cpp
    LIBS echorig::control_config echorig::core
    LABELS unit
    TIMEOUT 300)
endif()

# The core on the emulated ATmega162 (tests/control/wfcore_fw.c, the real
# firmware's compiler flags): host == AVR tick by tick in closed loop, and
# wf_step's cycle cost (control_cycles; build it explicitly).
if(TARGET echorig_core AND TARGET echorig::avr AND TARGET echorig::hil_protocol
   AND ECHORIG_AVR_GCC)
  if(DEFINED ECHORIG_FW_F_CPU AND ECHORIG_FW_F_CPU)
    set(_wfc_fcpu ${ECHORIG_FW_F_CPU})
  else()
    set(_wfc_fcpu 14745600)
  endif()
  set(_wfc_elf ${CMAKE_CURRENT_BINARY_DIR}/wfcore.elf)
  add_custom_command(
    OUTPUT ${_wfc_elf}
    COMMAND ${ECHORIG_AVR_GCC} -mmcu=atmega162 -DF_CPU=${_wfc_fcpu}UL -std=c99 -Os -g -flto
            -mcall-prologues -mrelax -mstrict-X -fno-tree-scev-cprop -fno-split-wide-types
            -ffunction-sections -fdata-sections
            -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
            -I${ECHORIG_SOURCE_DIR}/include -I${ECHORIG_SOURCE_DIR}/hil/protocol/include
            -Wl,--gc-sections -o ${_wfc_elf}
            ${CMAKE_CURRENT_SOURCE_DIR}/wfcore_fw.c
            ${ECHORIG_SOURCE_DIR}/src/control/wallfollow.c
            ${ECHORIG_SOURCE_DIR}/hil/protocol/src/protocol.c
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/wfcore_fw.c
            ${ECHORIG_SOURCE_DIR}/src/control/wallfollow.c
            ${ECHORIG_SOURCE_DIR}/include/echorig/control/wallfollow.h
            ${ECHORIG_SOURCE_DIR}/hil/protocol/src/protocol.c
            ${ECHORIG_SOURCE_DIR}/hil/protocol/include/echorig/hil/protocol.h
    COMMENT "avr-gcc wfcore.elf (control core test firmware)"
    VERBATIM)
  add_custom_target(echorig_control_wfcore_fw DEPENDS ${_wfc_elf})
  add_library(echorig_control_avr_core STATIC avr_core.cpp)
  target_include_directories(echorig_control_avr_core PUBLIC ${ECHORIG_SOURCE_DIR}/hil/avr)
  target_link_libraries(echorig_control_avr_core PUBLIC echorig::control_config echorig::core
    echorig::avr echorig::hil_protocol PRIVATE echorig::warnings)
  add_executable(control_cycles EXCLUDE_FROM_ALL control_cycles.cpp closed_loop.cpp)
  target_link_libraries(control_cycles PRIVATE echorig_control_avr_core echorig::scenario
                        echorig::warnings)
  add_dependencies(control_cycles echorig_control_wfcore_fw)
  echorig_add_gtest(test_control_avr
    SOURCES test_control_avr.cpp closed_loop.cpp scene_gen.cpp
    LIBS echorig_control_avr_core
    LABELS unit hil
    TIMEOUT 300)
  add_dependencies(test_control_avr echorig_control_wfcore_fw)
  target_compile_definitions(test_control_avr PRIVATE ECHORIG_WFCORE_ELF="${_wfc_elf}")
endif()

# The controller over generated scenes (scene_gen.cpp), for
# docs/paper-reproduction.md (not a test; build it explicitly).
if(TARGET echorig_core AND EXISTS ${ECHORIG_SOURCE_DIR}/src/core/world.cpp)
  add_executable(control_family EXCLUDE_FROM_ALL control_family.cpp scene_gen.cpp
                 closed_loop.cpp)
  target_link_libraries(control_family PRIVATE echorig::control_config echorig::core
                        echorig::warnings)
endif()
