# trillium::lighting (runtime side): CPU mirrors of the shaders' lighting lookups
# (header-only: the octahedral mip-chain sampler of shaders/octahedral_map.glsl).
add_library(trillium_runtime_lighting INTERFACE)
target_include_directories(trillium_runtime_lighting INTERFACE "${TRILLIUM_SOURCE_ROOT}")
target_link_libraries(trillium_runtime_lighting INTERFACE glm::glm)
add_library(trillium::runtime_lighting ALIAS trillium_runtime_lighting)
