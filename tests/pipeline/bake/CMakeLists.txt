trillium_test(pipeline_bake_tests SOURCES object_bake_test.cpp LINKS trillium::bake trillium::container LABELS pipeline)
add_dependencies(pipeline_bake_tests trillium_cli)  # the interrupt test runs the real binary

# cmake/TrilliumArchive.cmake's bake rule in a Ninja project of its own (depfiles, no-op builds,
# the same bytes from another checkout).
add_test(NAME pipeline_bake_rule
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/bake_rule_test.sh" "${TRILLIUM_SOURCE_ROOT}"
          $<TARGET_FILE:trillium_cli> $<TARGET_FILE:trillium_validate>)
set_tests_properties(pipeline_bake_rule PROPERTIES LABELS pipeline TIMEOUT 300)
