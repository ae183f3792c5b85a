trillium_test(pipeline_slices_tests SOURCES slice_projection_test.cpp slice_mirrors_test.cpp LINKS trillium::slices LABELS pipeline)
