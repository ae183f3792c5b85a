# pipeline/generate: procedural meshes, maps and textures, the generated scenes, and the
# conventions proof (the direction map rendered by the reference).
trillium_test(pipeline_generate_tests
  SOURCES meshes_test.cpp environment_test.cpp floor_tiles_test.cpp generators_test.cpp
  LINKS trillium::pipeline_generate trillium::import trillium::image trillium::scene
  LABELS pipeline)

trillium_test(pipeline_generate_render_tests
  SOURCES render_test.cpp
  LINKS trillium::pipeline_generate trillium::pipeline_reference
  LABELS pipeline)

trillium_test(pipeline_generate_cli_tests
  SOURCES cli_test.cpp
  LINKS trillium::image nlohmann_json::nlohmann_json
  LABELS pipeline)
add_dependencies(pipeline_generate_cli_tests trillium_cli)
