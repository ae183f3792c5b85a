# The asset build step: scene -> object archive (and shard merging).
trillium_library(trillium_pipeline_bake
  SOURCES bake_settings.cpp material_plan.cpp object_bake.cpp preset.cpp
  PUBLIC trillium::container trillium::scene trillium::lighting trillium::quantize trillium::slices
         trillium_pipeline_parameterize trillium_pipeline_import
  PRIVATE trillium::visibility trillium_pipeline_subdivide trillium::pipeline_material
          trillium::pipeline_common fmt::fmt TBB::tbb)
add_library(trillium::bake ALIAS trillium_pipeline_bake)
target_link_libraries(trillium_pipeline_all INTERFACE trillium_pipeline_bake)
