# trillium::gpu: the GPU side of the basis and of coefficient sets: the tables and sparse-set
# layouts of shaders/gpu_layout.h, built on the CPU and uploaded, and the prefiltered
# environment texture.
trillium_library(trillium_runtime_gpu
  SOURCES
    basis_tables.cpp
    sparse_set.cpp
    environment_texture.cpp
  PUBLIC trillium::gl trillium::basis trillium::container)
add_library(trillium::gpu ALIAS trillium_runtime_gpu)
