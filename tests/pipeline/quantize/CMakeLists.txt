trillium_test(pipeline_quantize_tests
  SOURCES coefficient_budget_test.cpp
  LINKS trillium::quantize
  LABELS pipeline)
