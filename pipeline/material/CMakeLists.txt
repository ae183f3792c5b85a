# pipeline/material: a resolved material's BRDF at a surface point (factors times textures,
# texture lookups at glTF texture coordinates), shared by the bake and the reference renderer.
trillium_library(trillium_pipeline_material
  SOURCES material_brdf.cpp texture.cpp
  PUBLIC trillium::pipeline_brdf trillium::import trillium::image glm::glm)
add_library(trillium::pipeline_material ALIAS trillium_pipeline_material)
target_link_libraries(trillium_pipeline_all INTERFACE trillium_pipeline_material)
