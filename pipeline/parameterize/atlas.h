// The atlas that carries a mesh's visibility textures, and the texel samples the bake shoots from.
//
// Charts (segmentation.h). Faces are grouped into charts, each mapped by orthographic projection
// along its axis onto the chart plane, so a face keeps its shape up to the foreshortening n·axis:
//   - every face of a chart has n·axis >= 1 / max_density_ratio (first each face takes the closest
//     of the six axis directions, so n·axis >= 1/sqrt 3; small charts then merge into a
//     neighbour wherever the looser bound holds);
//   - the projected triangles of a chart never overlap (the projection is injective);
//   - two faces of a chart that come within contact_margin_texels of each other in its plane are
//     connected through the chart right there, or lie within twice that of each other over the
//     mesh, so a chart never brings the two walls of a crevice next to each other in the texture
//     (the margin is in texels of the scale the segmentation expected; the stats give it in final
//     texels);
//   - faces are adjacent when they share an edge of vertex indices, so a chart never straddles a
//     vertex split of the input (a hard normal edge or a material uv seam): the shading normal and
//     with it the local frame are continuous over a chart.
// All charts share one scale (texels per metre), so the world-space texel density varies only by
// the foreshortening: between 1 and max_density_ratio over the whole mesh. Each chart is turned to
// its minimum-area bounding rectangle and packed, in quarter turns, by a bitmap packer that lets
// charts interlock (packer.h); the scale is the largest at which they fit (to 0.3%).
//
// Texels. Texel (x, y) is texel_sample[y * width + x]; its centre has atlas uv ((x + 0.5) / width,
// (y + 0.5) / height) (row 0 is uploaded first: uv.y = 0 there, as glTexImage2D stores it).
// A chart claims every texel that a bilinear lookup anywhere on it can read: every texel whose
// centre is within Chebyshev distance 1 (texel units, + 1/256 for the sub-texel precision of GPU
// filtering) of one of its projected faces. No texel is claimed twice, so bilinear filtering
// anywhere on a chart reads that chart's texels only (gutters are at least one texel wide, two
// between charts). Of a chart's texels,
//   covered  the centre lies in one of its faces (inclusive; on a shared edge the lower face
//            index); the sample is the surface point under the centre;
//   gutter   the rest; the sample is the closest point (in the chart plane) of the chart's faces,
//            i.e. the chart clamped, so a gutter texel holds the value its own chart has at its
//            edge. Gutter texels are baked like covered ones (their samples are distinct points,
//            and the bake costs (covered + gutter) / covered of the covered texels alone).
// Utilization = covered texels / (width * height). Faces smaller than a texel may hold no texel
// centre (stats.faces_with_covered_texel counts those that do); their lookups still read only
// their chart's texels, whose samples are their chart's nearest surface points.
//
// The ground (TriangleMesh::is_ground) is a single planar chart with a texture of its own that
// covers only a square around the other meshes (ground_extent times the largest side of their
// bounding box, centred on it, moved onto the ground at its edge); its atlas uvs extend linearly
// beyond [0, 1] and the runtime samples it with CLAMP_TO_EDGE, so the ground outside the square
// takes the square's edge value (far from the objects: no shadow there).
//
// Determinism: the result depends only on the mesh and the options, never on the thread count.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "format/conventions/local_frame.h"
#include "pipeline/import/triangle_mesh.h"

namespace trillium::pipeline::parameterize {

inline constexpr uint32_t kNoChart = 0xffffffffu;
inline constexpr uint32_t kNoSample = 0xffffffffu;

enum class TexelKind : uint8_t { kEmpty = 0, kCovered = 1, kGutter = 2 };

// The point a texel's value is baked at.
struct TexelSample {
  uint32_t texel = 0;  // y * width + x
  uint32_t chart = kNoChart;
  uint32_t face = 0;  // triangle of Atlas::mesh (the input's triangle with the same index)
  TexelKind kind = TexelKind::kEmpty;
  glm::vec3 barycentric{0.0f};       // of `position` w.r.t. the face's corners; >= 0, sum 1
  glm::vec3 position{0.0f};          // world space, metres, on the face
  glm::vec3 geometric_normal{0.0f};  // unit, the face's, on its counter-clockwise side
  // make_local_frame(interpolated vertex normal, chart frame tangent); frame.n is the (unit)
  // shading normal.
  conventions::LocalFrameF frame{};
  const glm::vec3& shading_normal() const { return frame.n; }
};

struct Chart {
  glm::vec3 axis{0.0f};           // unit projection direction; n·axis >= 1/max_density_ratio
  glm::vec3 frame_tangent{0.0f};  // unit, perpendicular to axis (the frame's tangent reference)
  uint32_t faces = 0;
  double area = 0.0;              // world, m^2
  glm::ivec2 origin{0}, size{0};  // bounding box of its texels in the atlas
  int rotation = 0;               // quarter turns applied when packing (for debugging views)
  uint32_t covered_texels = 0, gutter_texels = 0;
};

struct AtlasStats {
  uint32_t charts = 0;
  uint32_t grown_charts = 0;  // before small charts merged into their neighbours
  size_t faces = 0;
  size_t covered_texels = 0, gutter_texels = 0;
  double utilization = 0.0;  // covered / (width * height)
  double claimed = 0.0;      // (covered + gutter) / (width * height): the texels baked
  // Texels per metre along any direction on any face: the smallest and largest singular value of
  // the surface-to-texture map over all faces, and their ratio (<= max_density_ratio).
  double density_min = 0.0, density_max = 0.0, density_ratio = 0.0;
  size_t faces_with_covered_texel = 0;  // the others are smaller than a texel
  double max_tangent_alignment = 0.0;   // max |frame tangent · vertex normal| over all vertices
  double contact_margin_texels = 0.0;   // the margin the segmentation used, in final texels
  int segmentation_passes = 0;          // segmentations run (the margin depends on the scale)
  int packing_attempts = 0;
  double seconds = 0.0;  // wall time of the build (not part of the result proper)
  std::string summary(const std::string& name) const;  // one line
};

struct Atlas {
  uint32_t width = 0, height = 0;
  double texels_per_metre = 0.0;  // the chart scale (texels per metre in the chart planes)
  // The input mesh with every vertex split into one copy per chart that uses it (ordered by
  // (input vertex, chart)); triangles keep their order and index, re-pointed at the copies;
  // positions, normals, uvs and tangents are copied.
  TriangleMesh mesh;
  std::vector<uint32_t> source_vertex;   // per mesh vertex: the input vertex it copies
  std::vector<glm::vec2> atlas_uv;       // per mesh vertex, in the texel convention above
  std::vector<glm::vec3> frame_tangent;  // per mesh vertex: its chart's frame tangent
  std::vector<uint32_t> face_chart;      // per triangle
  std::vector<Chart> charts;
  std::vector<uint32_t> texel_sample;  // width * height: index into samples, or kNoSample
  std::vector<TexelSample> samples;    // one per claimed texel, in texel order
  AtlasStats stats;

  TexelKind kind(uint32_t x, uint32_t y) const {
    const uint32_t s = texel_sample[static_cast<size_t>(y) * width + x];
    return s == kNoSample ? TexelKind::kEmpty : samples[s].kind;
  }
};

struct AtlasOptions {
  // Size: with texels_per_metre == 0 (default) the atlas is resolution x resolution texels and
  // the scale is the largest whose charts fit (`--atlas-res N`). With texels_per_metre > 0
  // (`--atlas-density D`) the scale is that and the atlas is the smallest square (a multiple of 4
  // texels, at most max_resolution) that fits.
  int resolution = 1024;
  double texels_per_metre = 0.0;
  int max_resolution = 16384;
  // Largest allowed 1 / (n·axis) within a chart: the bound on the density ratio (<= 2).
  double max_density_ratio = 1.9;
  // Chart faces closer than this (texels, in the chart plane) must be near on the surface.
  // 2 sqrt 2 + a little: two points closer than 2 texels in Chebyshev distance, in any packing
  // rotation, can share a bilinear texel.
  double contact_margin_texels = 2.9;
  // Ground: the textured square is ground_extent times the largest side of the other meshes'
  // bounding box; its resolution is ground_resolution (0: `resolution`, or with a density target,
  // that density).
  double ground_extent = 4.0;
  int ground_resolution = 0;
  int threads = 0;  // 0: all cores (oneTBB default)
};

// Builds the atlas of one (non-ground) mesh. Throws std::invalid_argument "<mesh>: ..." for
// invalid input (a face index out of range, a zero-area face, non-finite positions, no faces) and
// for an atlas too small to hold the charts at any scale (the message gives the chart count).
Atlas build_atlas(const TriangleMesh& mesh, const AtlasOptions& options = {});

// The ground's atlas: `mesh` must be planar (every face normal within 1e-3 of the mean; the
// positions within 1e-5 of the plane, relative to the extent); focus_min/focus_max: the world
// bounding box of the other meshes (an empty box, min > max, maps the whole ground).
Atlas build_ground_atlas(const TriangleMesh& mesh, const glm::dvec3& focus_min,
                         const glm::dvec3& focus_max, const AtlasOptions& options = {});

// Every mesh of a scene: build_ground_atlas for the ground (focused on the others), build_atlas
// for the rest.
std::vector<Atlas> build_atlases(const std::vector<TriangleMesh>& meshes,
                                 const AtlasOptions& options = {});

}  // namespace trillium::pipeline::parameterize
