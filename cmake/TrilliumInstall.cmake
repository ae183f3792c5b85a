# `cmake --install build --prefix P`: the tools, the libraries, the public headers and a CMake
# package (find_package(Trillium CONFIG) with Trillium::format, Trillium::runtime,
# Trillium::pipeline), a version file and a pkg-config file for the format layer.
#
#   P/bin/trillium, trillium-validate, trillium-player
#   P/lib/libtrillium_*.a, libtrillium_format_draco.so
#   P/include/trillium/<format|runtime|pipeline>/...   only the headers a consumer needs
#   P/lib/cmake/Trillium/   TrilliumConfig.cmake, TrilliumConfigVersion.cmake, TrilliumTargets.cmake,
#                           TrilliumArchive.cmake (trillium_add_archive)
#   P/lib/pkgconfig/trillium-format.pc
#
# Shaders are not installed: the runtime embeds every file of shaders/ in the library
# (runtime/gl/shader_library.h), so an installed runtime needs no file beside it.
#
# Public headers are computed, not listed: the #include "..." closure of each layer's entry
# headers below. A header that no entry reaches (a parser's internals, a kernel's helpers) stays
# out of the install.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(TRILLIUM_FORMAT_ENTRY_HEADERS
  format/container/archive_io.h format/container/archive.h format/container/diagnostics.h
  format/container/limits.h format/validate/validator.h format/scene/scene.h
  format/image/image.h format/image/tonemap.h format/io/atomic_file.h
  format/basis/geodesic_tree.h format/basis/haar_basis.h format/basis/sparse_wavelets.h
  format/conventions/camera.h format/conventions/environment_mapping.h
  format/conventions/local_frame.h format/conventions/octahedral_map.h
  format/conventions/rotation_grid.h format/conventions/view_grid.h)
set(TRILLIUM_RUNTIME_ENTRY_HEADERS
  runtime/embed/trillium_view.h runtime/render/renderer.h runtime/scene/resident_scene.h runtime/scene/render_frame.h
  runtime/scene/shading_options.h runtime/cpu/evaluator.h runtime/gl/context.h
  runtime/gl/readback.h runtime/gl/gpu_timer.h)
set(TRILLIUM_PIPELINE_ENTRY_HEADERS
  pipeline/bake/object_bake.h pipeline/bake/preset.h pipeline/import/scene_import.h
  pipeline/lighting/environment_source.h pipeline/lighting/light_table.h
  pipeline/lighting/prefilter.h pipeline/reference/renderer.h pipeline/metrics/metrics.h
  pipeline/common/depfile.h)

# The repository-relative headers that `headers` include, transitively (themselves included).
function(trillium_header_closure out)
  set(todo ${ARGN})
  set(seen "")
  while(todo)
    list(POP_FRONT todo header)
    if(header IN_LIST seen OR NOT EXISTS "${TRILLIUM_SOURCE_ROOT}/${header}")
      continue()
    endif()
    list(APPEND seen "${header}")
    file(STRINGS "${TRILLIUM_SOURCE_ROOT}/${header}" lines REGEX "^#include \"")
    foreach(line IN LISTS lines)
      string(REGEX REPLACE "^#include \"([^\"]+)\".*" "\\1" included "${line}")
      list(APPEND todo "${included}")
    endforeach()
  endwhile()
  list(SORT seen)
  set(${out} "${seen}" PARENT_SCOPE)
endfunction()

# The layers as consumers link them.
add_library(trillium_format INTERFACE)
target_link_libraries(trillium_format INTERFACE trillium_format_container trillium_format_validate
  trillium_format_scene trillium_format_image trillium_format_io trillium_format_conventions
  trillium_format_basis)
set_target_properties(trillium_format PROPERTIES EXPORT_NAME format)
set(trillium_layers trillium_format)
if(TRILLIUM_BUILD_RUNTIME)
  add_library(trillium_runtime INTERFACE)
  # No context library: the embedding API draws on the caller's context, so Trillium::runtime
  # links no GLFW and no EGL (Trillium::runtime_gl_context has runtime/gl/context.h's).
  target_link_libraries(trillium_runtime INTERFACE trillium_format trillium_runtime_embed
    trillium_runtime_render trillium_runtime_cpu trillium_runtime_scene trillium_runtime_gpu
    trillium_runtime_gl trillium_runtime_lighting)
  set_target_properties(trillium_runtime PROPERTIES EXPORT_NAME runtime)
  list(APPEND trillium_layers trillium_runtime)
endif()
if(TRILLIUM_BUILD_PIPELINE)
  target_link_libraries(trillium_pipeline_all INTERFACE trillium_format)
endif()

get_property(trillium_install_targets GLOBAL PROPERTY TRILLIUM_INSTALL_TARGETS)
install(TARGETS ${trillium_install_targets} ${trillium_layers}
  EXPORT TrilliumTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The tools find the Draco library beside them, relocatably.
set(trillium_tools trillium_validate)
if(TRILLIUM_BUILD_PIPELINE)
  list(APPEND trillium_tools trillium_cli)
endif()
if(TARGET trillium_player)
  list(APPEND trillium_tools trillium_player)
endif()
foreach(tool IN LISTS trillium_tools)
  set_target_properties(${tool} PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endforeach()
set_target_properties(trillium_validate PROPERTIES EXPORT_NAME trillium-validate)
if(TARGET trillium_cli)
  set_target_properties(trillium_cli PROPERTIES EXPORT_NAME trillium)
endif()
if(TARGET trillium_player)
  set_target_properties(trillium_player PROPERTIES EXPORT_NAME trillium-player)
endif()
install(TARGETS ${trillium_tools} EXPORT TrilliumTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(trillium_entry_headers ${TRILLIUM_FORMAT_ENTRY_HEADERS})
if(TRILLIUM_BUILD_RUNTIME)
  list(APPEND trillium_entry_headers ${TRILLIUM_RUNTIME_ENTRY_HEADERS})
endif()
if(TRILLIUM_BUILD_PIPELINE)
  list(APPEND trillium_entry_headers ${TRILLIUM_PIPELINE_ENTRY_HEADERS})
endif()
trillium_header_closure(trillium_public_headers ${trillium_entry_headers})
foreach(header IN LISTS trillium_public_headers)
  get_filename_component(dir "${header}" DIRECTORY)
  install(FILES "${TRILLIUM_SOURCE_ROOT}/${header}"
          DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/trillium/${dir}")
endforeach()

set(trillium_cmake_dir "${CMAKE_INSTALL_LIBDIR}/cmake/Trillium")
install(EXPORT TrilliumTargets NAMESPACE Trillium:: DESTINATION "${trillium_cmake_dir}")
configure_package_config_file("${TRILLIUM_SOURCE_ROOT}/cmake/TrilliumConfig.cmake.in"
  "${CMAKE_BINARY_DIR}/TrilliumConfig.cmake" INSTALL_DESTINATION "${trillium_cmake_dir}")
write_basic_package_version_file("${CMAKE_BINARY_DIR}/TrilliumConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}" COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_BINARY_DIR}/TrilliumConfig.cmake"
              "${CMAKE_BINARY_DIR}/TrilliumConfigVersion.cmake"
              "${TRILLIUM_SOURCE_ROOT}/cmake/TrilliumArchive.cmake"
        DESTINATION "${trillium_cmake_dir}")

configure_file("${TRILLIUM_SOURCE_ROOT}/cmake/trillium-format.pc.in"
  "${CMAKE_BINARY_DIR}/trillium-format.pc" @ONLY)
install(FILES "${CMAKE_BINARY_DIR}/trillium-format.pc"
        DESTINATION "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
