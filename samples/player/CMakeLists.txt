# trillium-player: the sample player (window with Dear ImGui, or --headless through EGL), a
# client of the embedding API (runtime/embed/trillium_view.h) on contexts of its own.
trillium_executable(trillium_player OUTPUT_NAME trillium-player
  SOURCES
    main.cpp
    headless.cpp
    headless_cpu.cpp
    frame_output.cpp
    orbit_camera.cpp
    player_options.cpp
    window.cpp
  LINKS trillium::runtime_embed trillium::gl_context trillium::runtime_cpu trillium::scene
        trillium::container trillium::image trillium::statistics CLI11::CLI11 PkgConfig::IMGUI glfw nlohmann_json::nlohmann_json fmt::fmt)
target_include_directories(trillium_player PRIVATE "${TRILLIUM_SOURCE_ROOT}")
