# pipeline/parameterize: the per-mesh atlas of the visibility textures and its texel samples.
trillium_library(trillium_pipeline_parameterize
  SOURCES
    mesh_graph.cpp
    segmentation.cpp
    chart_layout.cpp
    packer.cpp
    fit.cpp
    assemble.cpp
    atlas.cpp
    ground_atlas.cpp
  PUBLIC glm::glm TBB::tbb
  PRIVATE fmt::fmt)
add_library(trillium::pipeline_parameterize ALIAS trillium_pipeline_parameterize)
target_link_libraries(trillium_pipeline_all INTERFACE trillium_pipeline_parameterize)
