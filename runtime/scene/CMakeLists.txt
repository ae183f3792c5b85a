# trillium::runtime_scene: the resident, decoded scene that both renderers shade from
# (resident_scene.h), in the packed layout of shaders/render/render_layout.h, with per-part
# memory accounting; the float rotation-grid lookups the shaders mirror.
trillium_library(trillium_runtime_scene
  SOURCES
    level_maps.cpp
    lobe_models.cpp
    memory_report.cpp
    render_frame.cpp
    resident_scene.cpp
    rotation_lookup.cpp
    scene_files.cpp
    set_layout_plan.cpp
    shading_options.cpp
    weight_texture.cpp
  PUBLIC trillium::gpu trillium::container trillium::conventions trillium::image
         trillium::runtime_lighting nlohmann_json::nlohmann_json fmt::fmt)
add_library(trillium::runtime_scene ALIAS trillium_runtime_scene)
