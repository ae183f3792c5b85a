trillium_test(format_view_grid_tests SOURCES view_grid_test.cpp LINKS trillium::conventions LABELS format)
