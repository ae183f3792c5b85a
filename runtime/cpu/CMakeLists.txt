# trillium::runtime_cpu: the CPU rasterizer and evaluator, the GL renderer's image on the CPU
# (the same packed scene and the same float arithmetic as shaders/render/).
trillium_library(trillium_runtime_cpu
  SOURCES
    evaluator.cpp
    glossy.cpp
    light_tree.cpp
    rasterizer.cpp
    shading_kernel.cpp
    surface_kernel.cpp
    triple_kernel.cpp
  PUBLIC trillium::runtime_scene trillium::gpu
  PRIVATE TBB::tbb)
add_library(trillium::runtime_cpu ALIAS trillium_runtime_cpu)
