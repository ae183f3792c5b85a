trillium_test(runtime_gl_tests
  SOURCES context_test.cpp shader_test.cpp upload_ring_test.cpp readback_timer_test.cpp
  LINKS trillium::gl
  LABELS runtime gl)

# The window test needs a display: ctest runs it under a private Xvfb (xvfb-run -a).
find_program(TRILLIUM_XVFB_RUN xvfb-run)
add_executable(runtime_gl_window_tests window_test.cpp)
target_link_libraries(runtime_gl_window_tests PRIVATE trillium::warnings trillium::gl_context
  GTest::gtest GTest::gtest_main)
set_target_properties(runtime_gl_window_tests PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")
if(TRILLIUM_XVFB_RUN)
  add_test(NAME runtime_gl_window_tests
    COMMAND "${TRILLIUM_XVFB_RUN}" -a -s "-screen 0 640x480x24" $<TARGET_FILE:runtime_gl_window_tests>)
else()
  add_test(NAME runtime_gl_window_tests COMMAND $<TARGET_FILE:runtime_gl_window_tests>)
endif()
set_tests_properties(runtime_gl_window_tests PROPERTIES LABELS "runtime;gl" TIMEOUT 120)
