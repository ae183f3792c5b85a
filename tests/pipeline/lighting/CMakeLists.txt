trillium_test(pipeline_lighting_tests SOURCES lighting_test.cpp LINKS trillium::lighting LABELS pipeline)
