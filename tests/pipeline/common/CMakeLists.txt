trillium_test(pipeline_common_tests SOURCES depfile_test.cpp LINKS trillium::pipeline_common LABELS pipeline)
