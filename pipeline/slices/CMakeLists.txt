#BRDF slices : the scalar lobes of each material projected onto the basis per view direction.
trillium_library(trillium_pipeline_slices SOURCES lobe_model.cpp slice_projection.cpp slice_mirrors.cpp PUBLIC
                     trillium_pipeline_brdf trillium::basis)
    add_library(trillium::slices ALIAS trillium_pipeline_slices)
        target_link_libraries(trillium_pipeline_all INTERFACE trillium_pipeline_slices)
