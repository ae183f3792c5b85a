# The `trillium` tool: one sub-command per command_<name>.cpp in this folder. Each such file
# defines `void register_<name>(CLI::App& app)`; the list is generated, so adding a command means
# adding one file.
file(GLOB command_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/command_*.cpp")
list(SORT command_sources)
set(declarations "")
set(calls "")
foreach(src IN LISTS command_sources)
  get_filename_component(stem "${src}" NAME_WE)
  string(REPLACE "command_" "" name "${stem}")
  string(APPEND declarations "void register_${name}(CLI::App& app);\n")
  string(APPEND calls "  register_${name}(app);\n")
endforeach()
configure_file(commands.h.in "${CMAKE_CURRENT_BINARY_DIR}/generated/commands.h" @ONLY)

trillium_executable(trillium_cli OUTPUT_NAME trillium
  SOURCES main.cpp ${command_sources}
  LINKS trillium::pipeline_all CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
target_include_directories(trillium_cli PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated" "${TRILLIUM_SOURCE_ROOT}")
