# Small utilities shared by the pipeline tools: progress bars, interruption, depfiles.
trillium_library(trillium_pipeline_common SOURCES progress.cpp interrupt.cpp depfile.cpp
  PRIVATE trillium::image trillium::io)
add_library(trillium::pipeline_common ALIAS trillium_pipeline_common)
target_link_libraries(trillium_pipeline_all INTERFACE trillium_pipeline_common)
