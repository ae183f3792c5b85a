// The fixed icosahedron that roots Trillium's spherical basis ("trillium-icosa-v1").
//
// Orientation (glTF world axes, +Y up): the 12 vertices are the cyclic permutations of
// (0, +-1, +-phi) normalised, phi = (1 + sqrt 5) / 2, numbered
//
//    0 (-1, phi, 0)   1 ( 1, phi, 0)   2 (-1,-phi, 0)   3 ( 1,-phi, 0)
//    4 ( 0,-1, phi)   5 ( 0, 1, phi)   6 ( 0,-1,-phi)   7 ( 0, 1,-phi)
//    8 ( phi, 0,-1)   9 ( phi, 0, 1)  10 (-phi, 0,-1)  11 (-phi, 0, 1)
//
// and the 20 faces (the roots of the hierarchy, in this order) list their corners
// counter-clockwise seen from outside. Changing either table changes the meaning of every baked
// coefficient, so it is versioned by name (kOrientationName) and guarded by a test.
#pragma once

#include <array>
#include <cstdint>

namespace trillium::basis {

inline constexpr const char* kOrientationName = "trillium-icosa-v1";

// Vertex k of the icosahedron as long double, correctly rounded from the exact value to within
// one unit of long double precision.
std::array<long double, 3> icosahedron_vertex(int k);

inline constexpr std::array<std::array<uint8_t, 3>, 20> kIcosahedronFaces = {{
    {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
    {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
    {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1},
}};

}  // namespace trillium::basis
