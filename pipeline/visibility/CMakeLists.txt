# The visibility bake: per-texel visible fraction of every leaf, by Embree ray streams.
trillium_library(trillium_pipeline_visibility
  SOURCES leaf_quadrature.cpp visibility_bake.cpp
  PUBLIC trillium::raytrace trillium::basis)
add_library(trillium::visibility ALIAS trillium_pipeline_visibility)
target_link_libraries(trillium_pipeline_all INTERFACE trillium_pipeline_visibility)
