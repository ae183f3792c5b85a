# pipeline/reference: the Monte Carlo reference renderer (direct lighting only, Embree 3 ray
# casting, environment importance sampling combined with BRDF sampling by MIS), the yardstick
# the bake is measured against.
trillium_library(trillium_pipeline_reference
  SOURCES
    piecewise_constant.cpp
    sampler.cpp
    lighting.cpp
    surface.cpp
    integrator.cpp
    renderer.cpp
  PUBLIC trillium::raytrace trillium::pipeline_material trillium::pipeline_brdf trillium::import trillium::image trillium::scene glm::glm
  PRIVATE TBB::tbb)
add_library(trillium::pipeline_reference ALIAS trillium_pipeline_reference)
target_link_libraries(trillium_pipeline_all INTERFACE trillium_pipeline_reference)
