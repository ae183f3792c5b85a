# The lighting stage: environments validated and projected, as a rotation table (the paper) or a
# prefiltered octahedral mip chain (the per-pixel lookup).
trillium_library(trillium_pipeline_lighting
  SOURCES environment_source.cpp prefilter.cpp light_table.cpp
  PUBLIC trillium::image trillium::scene trillium::conventions trillium::container
  PRIVATE fmt::fmt TBB::tbb trillium::pipeline_common)
add_library(trillium::lighting ALIAS trillium_pipeline_lighting)
target_link_libraries(trillium_pipeline_all INTERFACE trillium_pipeline_lighting)
