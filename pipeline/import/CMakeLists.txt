# trillium::import: everything a scene refers to, read into world-space triangle meshes with
# resolved materials (OFF, PLY, OBJ; glTF/GLB through TinyGLTF, Draco through draco_codec).

# Draco in a shared library of its own with all of Draco hidden: see draco_codec.h for why.
add_library(trillium_draco_codec SHARED draco_codec.cpp)
trillium_include_root(trillium_draco_codec PUBLIC)
target_link_libraries(trillium_draco_codec PRIVATE trillium::warnings draco::draco_static)
set_target_properties(trillium_draco_codec PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_options(trillium_draco_codec PRIVATE "LINKER:--exclude-libs,ALL" "LINKER:--no-undefined")

trillium_library(trillium_pipeline_import
  SOURCES
    clean_mesh.cpp
    gltf_import.cpp
    obj_reader.cpp
    off_reader.cpp
    ply_reader.cpp
    polygon_builder.cpp
    scene_import.cpp
  PUBLIC trillium::scene trillium::image
  PRIVATE trillium::container TinyGLTF::TinyGLTF trillium_draco_codec ${CMAKE_DL_LIBS})
add_library(trillium::import ALIAS trillium_pipeline_import)
target_link_libraries(trillium_pipeline_all INTERFACE trillium_pipeline_import)
