# Small utilities shared by the pipeline's tools (progress reporting).
trillium_library(trillium_pipeline_common SOURCES progress.cpp)
add_library(trillium::pipeline_common ALIAS trillium_pipeline_common)
target_link_libraries(trillium_pipeline_all INTERFACE trillium_pipeline_common)
