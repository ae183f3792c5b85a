trillium_test(pipeline_import_tests
  SOURCES
    clean_mesh_test.cpp
    gltf_import_test.cpp
    mesh_readers_test.cpp
    scene_import_test.cpp
  LINKS trillium::import trillium::container trillium_format_draco
  LABELS pipeline)

# A program that binds TinyGLTF's names to Draco's bundled copy (libdraco.so linked first) gets
# a clear error from the import, not a crash.
trillium_test(pipeline_import_link_guard_tests
  SOURCES link_guard_test.cpp
  LINKS draco::draco trillium::import
  LABELS pipeline)

# The trillium tool bakes a Draco-compressed glTF (importer and container in one program).
add_test(NAME pipeline_import_bake_gltf_draco
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/bake_gltf_draco.sh" $<TARGET_FILE:trillium_cli>
          $<TARGET_FILE:trillium_validate>)
set_tests_properties(pipeline_import_bake_gltf_draco PROPERTIES LABELS pipeline TIMEOUT 300)
