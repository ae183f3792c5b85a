# pipeline/brdf: the BRDFs shared by the bake and the reference renderer (Lambert, glTF
# metallic-roughness and its linear lobe decomposition, normalised Phong), each with evaluation,
# importance sampling and its density, in the local shading frame.
trillium_library(trillium_pipeline_brdf
  SOURCES
    lambert.cpp
    ggx.cpp
    metallic_roughness.cpp
    mr_lobes.cpp
    phong.cpp
  PUBLIC glm::glm)
add_library(trillium::pipeline_brdf ALIAS trillium_pipeline_brdf)
target_link_libraries(trillium_pipeline_all INTERFACE trillium_pipeline_brdf)
