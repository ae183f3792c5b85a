# Debian 12 packages only; ./run setup installs them.
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(draco REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

# Found in every configuration, the fuzz build included: format/ needs glm (header-only) and
# format/image needs OpenEXR, and finding an installed package builds nothing (the fuzz build
# compiles only what its fuzz targets link).
find_package(TBB REQUIRED)
find_package(OpenEXR 3 REQUIRED)
find_package(glm REQUIRED)
if(TRILLIUM_BUILD_PIPELINE)
  find_package(embree 3.13 REQUIRED)
  # Debian's OpenSubdivTargets.cmake names a static library the package does not ship, so the
  # shared CPU library is imported by hand.
  find_library(OSD_CPU_LIBRARY osdCPU REQUIRED)
  find_path(OSD_INCLUDE_DIR opensubdiv/far/topologyRefiner.h REQUIRED)
  add_library(trillium_opensubdiv INTERFACE)
  set_property(GLOBAL APPEND PROPERTY TRILLIUM_INSTALL_TARGETS trillium_opensubdiv)
  target_link_libraries(trillium_opensubdiv INTERFACE ${OSD_CPU_LIBRARY})
  target_include_directories(trillium_opensubdiv SYSTEM INTERFACE ${OSD_INCLUDE_DIR})
  add_library(OpenSubdiv::osdCPU ALIAS trillium_opensubdiv)
  find_package(TinyGLTF REQUIRED)
endif()
if(TRILLIUM_BUILD_RUNTIME)
  find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
  find_package(glfw3 3.3 REQUIRED)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
endif()
if(TRILLIUM_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(TRILLIUM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
