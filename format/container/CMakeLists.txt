# trillium::container: the archive format (format/spec/README.md): GLB + KHR_draco_mesh_compression
# geometry + the TRILLIUM_prt_relighting extension, its reader (streaming, bounds-checked) and
# writer (deterministic, atomic). Links nothing of pipeline/ or runtime/.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TRILLIUM_XXHASH REQUIRED IMPORTED_TARGET libxxhash)
pkg_check_modules(TRILLIUM_ZSTD REQUIRED IMPORTED_TARGET libzstd)

# The extension's JSON Schema files are built into the library, so the reader and the validator
# enforce exactly the files of format/spec/schema/.
file(GLOB TRILLIUM_SCHEMA_FILES CONFIGURE_DEPENDS "${TRILLIUM_SOURCE_ROOT}/format/spec/schema/*.schema.json")
list(SORT TRILLIUM_SCHEMA_FILES)
set(TRILLIUM_EMBEDDED_SCHEMAS "${CMAKE_CURRENT_BINARY_DIR}/embedded_schemas.cpp")
add_custom_command(
  OUTPUT "${TRILLIUM_EMBEDDED_SCHEMAS}"
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${TRILLIUM_EMBEDDED_SCHEMAS}
          "-DINPUTS=${TRILLIUM_SCHEMA_FILES}" -P "${CMAKE_CURRENT_SOURCE_DIR}/embed_schemas.cmake"
  DEPENDS ${TRILLIUM_SCHEMA_FILES} "${CMAKE_CURRENT_SOURCE_DIR}/embed_schemas.cmake"
  COMMENT "Embedding the TRILLIUM_prt_relighting JSON schemas"
  VERBATIM)

# Draco in a shared library of its own, built from Debian's static libdraco.a with every Draco
# symbol hidden: Debian's libdraco.so exports its own copy of TinyGLTF, which would replace the
# importer's in any program linking both (draco_mesh.h tells the story). One library for the
# archive's geometry (draco_codec.h) and the glTF importer's meshes (draco_mesh.h).
add_library(trillium_format_draco SHARED draco_codec.cpp draco_mesh.cpp)
trillium_include_root(trillium_format_draco PUBLIC)
target_link_libraries(trillium_format_draco PUBLIC trillium::basis glm::glm
  PRIVATE trillium::warnings draco::draco_static)
set_target_properties(trillium_format_draco PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_options(trillium_format_draco PRIVATE "LINKER:--exclude-libs,ALL")
# Every symbol resolved inside the library; not under the sanitizers, whose runtime the
# executable provides.
if(NOT TRILLIUM_FUZZ)
  target_link_options(trillium_format_draco PRIVATE "LINKER:--no-undefined")
endif()

trillium_library(trillium_format_container
  SOURCES
    archive.cpp
    archive_data.cpp
    archive_parser.cpp
    archive_parser_budget.cpp
    archive_parser_cross_check.cpp
    archive_parser_extension.cpp
    archive_parser_gltf.cpp
    archive_parser_owners.cpp
    archive_reader.cpp
    archive_writer.cpp
    buffer_codec.cpp
    byte_source.cpp
    coefficient_set.cpp
    diagnostics.cpp
    glb.cpp
    half_float.cpp
    json_io.cpp
    json_schema.cpp
    "${TRILLIUM_EMBEDDED_SCHEMAS}"
  PUBLIC trillium::basis glm::glm nlohmann_json::nlohmann_json
  PRIVATE trillium::io trillium_format_draco PkgConfig::TRILLIUM_XXHASH PkgConfig::TRILLIUM_ZSTD)
target_compile_definitions(trillium_format_container PRIVATE TRILLIUM_VERSION="${PROJECT_VERSION}")
add_library(trillium::container ALIAS trillium_format_container)
