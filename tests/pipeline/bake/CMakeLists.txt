trillium_test(pipeline_bake_tests SOURCES object_bake_test.cpp LINKS trillium::bake trillium::container LABELS pipeline)
add_dependencies(pipeline_bake_tests trillium_cli)  # the interrupt test runs the real binary
