// The paper's lighting table: the environment pre-rotated into the frames of a rotation grid
// (format/conventions/rotation_grid.h) and projected onto the basis at one level.
//
// Projection by energy-exact packets: the environment's prefiltered octahedral map
// (prefilter.h) at the mip whose texels are at most 1/8 of a leaf across is a set of packets,
// texel power = mean x 4 pi / n^2, each deposited whole into the leaf that contains its centre
// seen from the rotated frame (local direction R_s^T d). So the total power is exact for every
// rotation, a sun smaller than a leaf lands in one leaf with its full energy whatever the
// rotation (no aliasing), and the leaf means are exact up to packets straddling leaf borders
// (at most 1/8 of a leaf across).
//
// Cost: packets x rotations point locations (level 1, 7,000 rotations: ~16k packets each).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "format/container/archive.h"
#include "format/conventions/rotation_grid.h"

namespace trillium::pipeline {

struct PacketSet {
  std::vector<glm::vec3> directions;  // map frame, unit
  std::vector<glm::dvec3> power;      // radiance x solid angle
};

// Packets of a prefiltered chain (chain[m], octahedral, see prefilter.h) fine enough for `level`.
PacketSet packets_for_level(const std::vector<std::vector<glm::dvec3>>& chain, int base_size,
                            int level);

// Leaf means (RGB) at `level` of L_R(l) = L(R l), R local -> map frame.
std::vector<glm::dvec3> project_rotated(const PacketSet& packets, const glm::dmat3& r, int level);

struct LightTableOptions {
  int level = 1;
  conventions::RotationGrid grid = conventions::RotationGrid::hopf(2, 42);
  format::Encoding encoding = format::Encoding::kSnorm16;
  int threads = 0;  // 0: all cores
};

// The archive's RotationTable: dense wavelet coefficients, items 3 per sample (R, G, B).
format::RotationTable build_light_table(const std::vector<std::vector<glm::dvec3>>& chain,
                                        int base_size, const LightTableOptions& opt);

}  // namespace trillium::pipeline
