# trillium-player: the sample player (window with Dear ImGui, or --headless through EGL).
trillium_executable(trillium_player OUTPUT_NAME trillium-player
  SOURCES
    main.cpp
    headless.cpp
    headless_cpu.cpp
    frame_output.cpp
    orbit_camera.cpp
    player_options.cpp
    window.cpp
  LINKS trillium::runtime_render trillium::runtime_cpu trillium::scene trillium::container trillium::image
        CLI11::CLI11 PkgConfig::IMGUI glfw nlohmann_json::nlohmann_json fmt::fmt)
target_include_directories(trillium_player PRIVATE "${TRILLIUM_SOURCE_ROOT}")
