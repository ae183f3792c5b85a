# Conventions a scene and an archive are read with: camera rays, the environment mapping, the
# local frame (header-only), and the rotation grids of the lighting table.
trillium_library(trillium_format_conventions
  SOURCES rotation_grid.cpp
  PUBLIC trillium::basis glm::glm)
add_library(trillium::conventions ALIAS trillium_format_conventions)
