#Embree scenes shared by the visibility bake and the reference renderer.
trillium_library(trillium_pipeline_raytrace SOURCES embree_scene.cpp PUBLIC embree glm::glm)
    add_library(trillium::raytrace ALIAS trillium_pipeline_raytrace)
        target_link_libraries(trillium_pipeline_all INTERFACE trillium_pipeline_raytrace)
