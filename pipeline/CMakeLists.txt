# pipeline/: the asset build step (import, subdivide, parameterize, bake, quantize) and the
# Monte Carlo reference. May use Embree, OpenSubdiv and OpenEXR. One sub-folder per stage; each
# stage library adds itself to trillium::pipeline_all, which the tools link.
add_library(trillium_pipeline_all INTERFACE)
add_library(trillium::pipeline_all ALIAS trillium_pipeline_all)
set_property(GLOBAL APPEND PROPERTY TRILLIUM_INSTALL_TARGETS trillium_pipeline_all)
set_target_properties(trillium_pipeline_all PROPERTIES EXPORT_NAME pipeline)
target_link_libraries(trillium_pipeline_all INTERFACE trillium::basis)
trillium_add_subdirectories()
