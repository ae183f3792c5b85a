# trillium::import: everything a scene refers to, read into world-space triangle meshes with
# resolved materials (OFF, PLY, OBJ; glTF/GLB through TinyGLTF, Draco through the format's
# Draco library, format/container/draco_mesh.h).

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
  PRIVATE trillium::container TinyGLTF::TinyGLTF trillium_format_draco ${CMAKE_DL_LIBS})
add_library(trillium::import ALIAS trillium_pipeline_import)
target_link_libraries(trillium_pipeline_all INTERFACE trillium_pipeline_import)
