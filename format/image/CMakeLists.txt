# trillium::image: linear float images (OpenEXR, Radiance .hdr, PNG/JPEG through stb), written
# atomically (trillium::io), and the display encoding (tone mappers + sRGB) shared with
# shaders/tonemap.glsl.
# The sanitizer fuzz configuration finds neither OpenEXR nor glm (cmake/TrilliumDependencies.cmake)
# and builds nothing that needs images.
if(NOT TARGET OpenEXR::OpenEXR OR NOT TARGET glm::glm)
  message(STATUS "format/image: skipped (OpenEXR or glm not found in this configuration)")
  return()
endif()
trillium_library(trillium_format_image
  SOURCES
    exr_io.cpp
    image_io.cpp
    stb_io.cpp
    tonemap.cpp
  PUBLIC glm::glm
  PRIVATE trillium::io OpenEXR::OpenEXR PkgConfig::STB)
add_library(trillium::image ALIAS trillium_format_image)
