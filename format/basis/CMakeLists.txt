trillium_library(trillium_format_basis
  SOURCES
    icosahedron.cpp
    spherical_triangle.cpp
    geodesic_tree.cpp
    haar_basis.cpp
    projection.cpp
    sparse_wavelets.cpp
    tree_mirror.cpp
  PUBLIC glm::glm)
add_library(trillium::basis ALIAS trillium_format_basis)
