// Small archives built in memory from analytic data, for the runtime tests (scene, CPU, GL
// parity) and the player's tests: a sphere on a ground plane under a sky with a sun.
//
//   geometry    a UV sphere (radius 0.5, centre (0, 0.5, 0), `segments` x segments / 2) and a
//               ground square (side 4 at y = 0, a 4 x 4 grid of quads), each with its own
//               visibility texture (so renderers handle several atlases); the ground carries uv0
//               and tangents for its normal map
//   visibility  exact: a ray from the texel's point is blocked by the sphere (ground texels)
//               or below y = 0 (sphere texels), and below the geometric tangent plane; projected
//               onto leaf means at `level` (2 x 2 quadrature points per leaf), analysed and cut
//               to the `k` largest nodes, stored snorm16 in 3 bands; the ground's border texels
//               are left uncovered (gutters)
//   BRDF        "lambert" max(cos, 0) / pi (constant view grid) and a Phong-like lobe
//               (e + 2) / (2 pi) max(0, r . w)^e cos (octahedral-hemisphere, 3 x 3 views), both
//               projected crudely (leaf means, k largest); the Phong lobe carries its
//               directional albedo every 5 degrees (format 1.2 energy correction)
//   materials   sphere: constant weights of both lobes; ground: per-texel weights (a checker)
//   lighting    sky (blue-ish, brighter up) plus a sun disk, as a prefiltered equal-area
//               octahedral chain (base 64) and rotation tables: light 0 hopf-icosa (1, 8) and
//               prefiltered, light 1 euler-zyz (6, 4, 6) only (no prefiltered map)
//   normal map  a bump pattern on the ground material (SceneOptions::normal_maps)
#pragma once

#include <memory>
#include <vector>

#include <glm/vec3.hpp>

#include "format/container/archive.h"
#include "format/image/image.h"
#include "runtime/scene/resident_scene.h"

namespace trillium::testing {

struct AnalyticSceneOptions {
  int level = 3;
  int table_level = 3;
  size_t k = 40;  // nodes kept per texel
  int sphere_segments = 16;
  int sphere_atlas = 16;  // sphere atlas: 2n x n texels
  int ground_atlas = 12;  // n x n texels
  // White furnace: V = 1 everywhere, one Lambert lobe of albedo 0.5 on both materials, and a
  // constant environment of 1 (so every mode must give B = 0.5 up to the projection's
  // quadrature error).
  bool furnace = false;
  // The visibility sets' encoding (the BRDF slices stay as described above).
  format::Encoding v_encoding = format::Encoding::kSnorm16;
  // The view-sliced lobe's kind. Its slices are the Phong lobe either way; a kind with an
  // analytic form (runtime/scene/lobe_models.h, e.g. "mr-metal-base") makes the wavelet modes
  // shade it in the glossy occlusion form, whose exact side evaluates that form.
  std::string glossy_kind = "phong-test";
};

struct AnalyticScene {
  format::ObjectArchive object;
  std::vector<format::LightArchive> lights;
  std::vector<runtime::NormalMapSource> normal_maps;
};

// Built once per option set and process (a few hundred milliseconds).
const AnalyticScene& analytic_scene(const AnalyticSceneOptions& options = {});

// The analytic lighting in the map frame (before rotation and intensity).
glm::dvec3 analytic_sky(const glm::dvec3& direction);

// A resident scene of the analytic archives (normal maps included).
runtime::ResidentScene analytic_resident_scene(const AnalyticSceneOptions& options = {},
                                               int resident_bands = -1);

}  // namespace trillium::testing
