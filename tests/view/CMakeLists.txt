# echorig_view: the page's data (unit) and the page in headless Chromium.
echorig_add_gtest(test_view_replay SOURCES test_replay.cpp LIBS echorig::view LABELS unit)
if(TARGET echorig-view)
  add_test(NAME view.bad_run_dir
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_run_dir.sh $<TARGET_FILE:echorig-view>)
  set_tests_properties(view.bad_run_dir PROPERTIES LABELS unit TIMEOUT 60)
endif()

# Debian's chromium; scripts/dev installs it.
find_program(ECHORIG_CHROMIUM NAMES chromium chromium-browser)
find_program(ECHORIG_TEST_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT ECHORIG_CHROMIUM OR NOT ECHORIG_TEST_PYTHON3 OR NOT TARGET echorig OR NOT TARGET echorig-view)
  message(STATUS "chromium or python3 not found: the replay page test is not registered")
  return()
endif()
add_test(NAME view.replay_page_in_chromium
  COMMAND ${ECHORIG_TEST_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/replay_test.py
          $<TARGET_FILE:echorig> $<TARGET_FILE:echorig-view> ${ECHORIG_CHROMIUM})
set_tests_properties(view.replay_page_in_chromium PROPERTIES LABELS integration TIMEOUT 300)
