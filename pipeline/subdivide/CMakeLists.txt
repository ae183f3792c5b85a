# pipeline/subdivide: Loop / Catmull-Clark limit surfaces through OpenSubdiv (Far, CPU only).
trillium_library(trillium_pipeline_subdivide
  SOURCES
    control_cage.cpp
    subdivide.cpp
  PUBLIC glm::glm
  PRIVATE OpenSubdiv::osdCPU fmt::fmt)
add_library(trillium::pipeline_subdivide ALIAS trillium_pipeline_subdivide)
target_link_libraries(trillium_pipeline_all INTERFACE trillium_pipeline_subdivide)
