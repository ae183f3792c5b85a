trillium_test(pipeline_metrics_tests
  SOURCES metrics_test.cpp compare_command_test.cpp
  LINKS trillium::metrics
  LABELS pipeline)
# compare_command_test runs the real `trillium compare`.
add_dependencies(pipeline_metrics_tests trillium_cli)
