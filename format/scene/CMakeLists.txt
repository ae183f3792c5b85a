# trillium::scene: the JSON scene description (README.md) and glTF files taken as scenes.
# Parsing and validation only; pipeline/import reads the meshes and images it names.
if(NOT TARGET glm::glm)  # the sanitizer fuzz configuration has no glm
  message(STATUS "format/scene: skipped (glm not found in this configuration)")
  return()
endif()
trillium_library(trillium_format_scene
  SOURCES
    gltf_scene.cpp
    json_reader.cpp
    scene.cpp
    scene_json.cpp
  PUBLIC glm::glm nlohmann_json::nlohmann_json)
add_library(trillium::scene ALIAS trillium_format_scene)
