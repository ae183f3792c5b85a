# pipeline/sweep: `trillium sweep`, the measured speed/accuracy trade. Runs the sibling tools
# (trillium bake / light / reference, trillium-player) as programs and links no runtime code; the
# spherical-harmonic PRT baseline (sh.h) ray-traces with pipeline/raytrace's Embree scene.
trillium_library(trillium_pipeline_sweep
  SOURCES
    sh.cpp
    grid.cpp
    pareto.cpp
    tables.cpp
    plot.cpp
    convergence.cpp
    subprocess.cpp
    mask.cpp
    runner.cpp
  PUBLIC trillium::pipeline_reference trillium::metrics trillium::image trillium::scene
         nlohmann_json::nlohmann_json glm::glm
  PRIVATE trillium::io trillium::statistics TBB::tbb fmt::fmt PkgConfig::STB)
add_library(trillium::sweep ALIAS trillium_pipeline_sweep)
target_link_libraries(trillium_pipeline_all INTERFACE trillium_pipeline_sweep)
