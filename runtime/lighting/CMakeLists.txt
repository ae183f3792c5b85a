# trillium::lighting (runtime side): CPU mirrors of the shaders' lighting lookups (the
# octahedral mip-chain sampler of shaders/octahedral_map.glsl) and the split of an environment
# into a bounded remainder and compact sources that the per-pixel lookup integrates exactly.
trillium_library(trillium_runtime_lighting
  SOURCES
    irradiance_map.cpp
    light_split.cpp
  PUBLIC trillium::conventions glm::glm
  PRIVATE TBB::tbb)
add_library(trillium::runtime_lighting ALIAS trillium_runtime_lighting)
