# pipeline/generate: inputs that need no download (`trillium generate`): procedural meshes, the
# floor-tiles texture, environment maps streamed to EXR (constant, sun-sky, the direction map) and
# the generated scenes (sphere-box, direction-map, furnace, textured-floor).
trillium_library(trillium_pipeline_generate
  SOURCES
    meshes.cpp
    ply_writer.cpp
    environment_writer.cpp
    environment_maps.cpp
    floor_tiles.cpp
    generators.cpp
  PUBLIC trillium::import trillium::image glm::glm
  PRIVATE trillium::io OpenEXR::OpenEXR TBB::tbb nlohmann_json::nlohmann_json)
add_library(trillium::pipeline_generate ALIAS trillium_pipeline_generate)
target_link_libraries(trillium_pipeline_all INTERFACE trillium_pipeline_generate)
