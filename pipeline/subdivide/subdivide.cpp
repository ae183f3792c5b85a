#include "pipeline/subdivide/subdivide.h"

#include <opensubdiv/far/error.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>

#include <fmt/format.h>
#include <glm/geometric.hpp>

#include "format/conventions/local_frame.h"
#include "pipeline/subdivide/control_cage.h"

namespace trillium::pipeline::subdivide {
namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

// OpenSubdiv reports through a process-wide callback (it prints to stdout otherwise, which would
// corrupt --json output). Messages are kept per thread and attached to the exception.
thread_local std::string osd_messages;

void on_osd_error(Far::ErrorType, const char* message) {
  if (!osd_messages.empty()) osd_messages += "; ";
  osd_messages += message;
}
void on_osd_warning(const char* message) {
  on_osd_error(Far::FAR_NO_ERROR, message);
}

void install_osd_callbacks() {
  static std::once_flag once;
  std::call_once(once, [] {
    Far::SetErrorCallback(on_osd_error);
    Far::SetWarningCallback(on_osd_warning);
  });
}

// Primvar types in the form PrimvarRefiner expects (Clear, AddWithWeight), in double so that
// eight levels of stencils do not lose float precision.
struct Point {
  glm::dvec3 p{0.0};
  void Clear() { p = glm::dvec3(0.0); }
  void AddWithWeight(const Point& s, double w) { p += w * s.p; }
};

struct FaceVarying {
  glm::dvec2 uv{0.0};
  glm::dvec4 tangent{0.0};
  void Clear() { *this = FaceVarying{}; }
  void AddWithWeight(const FaceVarying& s, double w) {
    uv += w * s.uv;
    tangent += w * s.tangent;
  }
};

glm::dvec3 triangle_normal(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  return glm::cross(b - a, c - a);  // length = twice the area
}

}  // namespace

std::string SubdivisionReport::summary() const {
  std::string s;
  for (const Entry& e : entries) {
    if (e.scheme == "none") {
      s += fmt::format("{}: not subdivided ({} v / {} f)\n", e.mesh, e.vertices_in, e.faces_in);
      continue;
    }
    s += fmt::format("{}: {} x{}: {} v / {} f -> {} v / {} f ({:.2f} s", e.mesh, e.scheme, e.levels,
                     e.vertices_in, e.faces_in, e.vertices_out, e.faces_out, e.seconds);
    if (e.cage_polygons) s += fmt::format(", {} polygons rebuilt", e.cage_polygons);
    if (e.collapsed_faces) s += fmt::format(", {} faces collapsed by the weld", e.collapsed_faces);
    if (e.normal_fallbacks) s += fmt::format(", {} degenerate limit normals", e.normal_fallbacks);
    s += ")\n";
  }
  return s;
}

TriangleMesh subdivide_mesh(const TriangleMesh& mesh, int levels, SubdivisionReport::Entry* entry) {
  const auto start = std::chrono::steady_clock::now();
  if (levels < 1 || levels > kMaxLevels)
    throw std::invalid_argument(
        fmt::format("{}: subdivision level {} outside 1..{}", mesh.name, levels, kMaxLevels));

  const ControlCage cage = build_control_cage(mesh);
  const bool catmark = mesh.quads_source;
  // Every level multiplies faces by 4 (Catmull-Clark's first level turns an n-gon into n quads,
  // each split into 2 triangles at the end).
  const double faces_out =
      catmark ? 2.0 * std::ldexp(static_cast<double>(cage.face_vertices.size()), 2 * (levels - 1))
              : std::ldexp(static_cast<double>(cage.face_count()), 2 * levels);
  if (faces_out * 3.0 > 2147483647.0)
    throw std::invalid_argument(
        fmt::format("{}: {} levels would make {:.3g} triangles (more than 2^31 indices)", mesh.name,
                    levels, faces_out));
  if (cage.face_count() == 0)
    throw std::invalid_argument(fmt::format("{}: no faces to subdivide", mesh.name));

  const bool has_fvar = !cage.value_source.empty();
  Far::TopologyDescriptor desc;
  desc.numVertices = static_cast<int>(cage.positions.size());
  desc.numFaces = static_cast<int>(cage.face_count());
  desc.numVertsPerFace = cage.face_sizes.data();
  desc.vertIndicesPerFace = cage.face_vertices.data();
  Far::TopologyDescriptor::FVarChannel channel;
  if (has_fvar) {
    channel.numValues = static_cast<int>(cage.value_source.size());
    channel.valueIndices = cage.face_values.data();
    desc.numFVarChannels = 1;
    desc.fvarChannels = &channel;
  }

  Sdc::Options sdc;
  sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
  sdc.SetFVarLinearInterpolation(Sdc::Options::FVAR_LINEAR_CORNERS_ONLY);
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  install_osd_callbacks();
  osd_messages.clear();
  std::unique_ptr<Far::TopologyRefiner> refiner(Factory::Create(
      desc, Factory::Options(catmark ? Sdc::SCHEME_CATMARK : Sdc::SCHEME_LOOP, sdc)));
  if (!refiner)
    throw std::invalid_argument(
        fmt::format("{}: OpenSubdiv rejected the topology: {}", mesh.name, osd_messages));
  Far::TopologyRefiner::UniformOptions uniform(levels);
  uniform.fullTopologyInLastLevel = true;  // the limit masks walk the last level's neighbourhoods
  refiner->RefineUniform(uniform);

  // Refine level by level (the stencils of level l read level l - 1 only).
  Far::PrimvarRefinerReal<double> primvar(*refiner);
  std::vector<Point> points(cage.positions.size());
  for (size_t v = 0; v < points.size(); ++v) points[v].p = cage.positions[v];
  std::vector<FaceVarying> values(cage.value_source.size());
  for (size_t k = 0; k < values.size(); ++k) {
    const uint32_t src = cage.value_source[k];
    if (!mesh.uvs.empty()) values[k].uv = mesh.uvs[src];
    if (!mesh.tangents.empty()) values[k].tangent = mesh.tangents[src];
  }
  for (int level = 1; level <= levels; ++level) {
    std::vector<Point> next(refiner->GetLevel(level).GetNumVertices());
    primvar.Interpolate(level, points, next);
    points.swap(next);
    if (has_fvar) {
      std::vector<FaceVarying> next_values(refiner->GetLevel(level).GetNumFVarValues(0));
      primvar.InterpolateFaceVarying(level, values, next_values, 0);
      values.swap(next_values);
    }
  }
  std::vector<Point> limit(points.size()), du(points.size()), dv(points.size());
  primvar.Limit(points, limit, du, dv);
  std::vector<FaceVarying> limit_values(values.size());
  if (has_fvar) primvar.LimitFaceVarying(values, limit_values, 0);

  const Far::TopologyLevel& last = refiner->GetLevel(levels);
  const int nfaces = last.GetNumFaces();

  // Output vertex per level-S vertex, or per face-varying value when there is one.
  const size_t nout = has_fvar ? values.size() : points.size();
  std::vector<int> vertex_of_output(nout, -1);
  std::vector<glm::uvec3> triangles;
  triangles.reserve(static_cast<size_t>(faces_out));
  for (int f = 0; f < nfaces; ++f) {
    const auto fv = last.GetFaceVertices(f);
    int corner[4], out[4];
    for (int k = 0; k < fv.size(); ++k) corner[k] = fv[k];
    if (has_fvar) {
      const auto fval = last.GetFaceFVarValues(f, 0);
      for (int k = 0; k < fv.size(); ++k) out[k] = fval[k];
    } else {
      for (int k = 0; k < fv.size(); ++k) out[k] = fv[k];
    }
    for (int k = 0; k < fv.size(); ++k) vertex_of_output[out[k]] = corner[k];
    if (fv.size() == 3) {
      triangles.emplace_back(out[0], out[1], out[2]);
    } else {
      const double d02 = glm::distance(limit[corner[0]].p, limit[corner[2]].p);
      const double d13 = glm::distance(limit[corner[1]].p, limit[corner[3]].p);
      if (d02 <= d13) {
        triangles.emplace_back(out[0], out[1], out[2]);
        triangles.emplace_back(out[0], out[2], out[3]);
      } else {
        triangles.emplace_back(out[0], out[1], out[3]);
        triangles.emplace_back(out[1], out[2], out[3]);
      }
    }
  }

  // Limit normals; the area-weighted normal of the incident limit triangles stands in where the
  // tangents are degenerate, and decides nothing else.
  std::vector<glm::dvec3> fallback(points.size(), glm::dvec3(0.0));
  for (const glm::uvec3& t : triangles) {
    const int a = vertex_of_output[t[0]], b = vertex_of_output[t[1]], c = vertex_of_output[t[2]];
    const glm::dvec3 n = triangle_normal(limit[a].p, limit[b].p, limit[c].p);
    fallback[a] += n;
    fallback[b] += n;
    fallback[c] += n;
  }
  std::vector<glm::dvec3> normal(points.size());
  size_t fallbacks = 0;
  for (size_t v = 0; v < points.size(); ++v) {
    const glm::dvec3 n = glm::cross(du[v].p, dv[v].p);
    const double len = glm::length(n);
    const double scale = glm::length(du[v].p) * glm::length(dv[v].p);
    if (std::isfinite(len) && len > 1e-9 * scale && len > 0.0) {
      normal[v] = n / len;
    } else {
      const double fl = glm::length(fallback[v]);
      normal[v] = fl > 0.0 ? fallback[v] / fl : glm::dvec3(0.0, 1.0, 0.0);
      ++fallbacks;
    }
  }

  TriangleMesh out;
  out.name = mesh.name;
  out.material = mesh.material;
  out.is_ground = mesh.is_ground;
  out.subdivision = 0;
  out.quads_source = false;  // and no source_face: the limit triangles are faces of their own
  out.triangles = std::move(triangles);
  out.positions.resize(nout);
  out.normals.resize(nout);
  if (!mesh.uvs.empty()) out.uvs.resize(nout);
  if (!mesh.tangents.empty()) out.tangents.resize(nout);
  for (size_t o = 0; o < nout; ++o) {
    const int v = vertex_of_output[o];
    if (v < 0)
      throw std::logic_error(
          fmt::format("{}: level-{} value {} belongs to no face", mesh.name, levels, o));
    out.positions[o] = glm::vec3(limit[v].p);
    out.normals[o] = glm::vec3(normal[v]);
    if (!mesh.uvs.empty()) out.uvs[o] = glm::vec2(limit_values[o].uv);
    if (!mesh.tangents.empty()) {
      const glm::dvec4& t = limit_values[o].tangent;
      glm::dvec3 txyz = glm::dvec3(t) - glm::dot(glm::dvec3(t), normal[v]) * normal[v];
      const double len = glm::length(txyz);
      txyz = len > 1e-12 ? txyz / len : conventions::any_perpendicular(normal[v]);
      out.tangents[o] = glm::vec4(glm::vec3(txyz), t.w < 0.0 ? -1.0f : 1.0f);
    }
  }

  if (entry) {
    entry->mesh = mesh.name;
    entry->scheme = catmark ? "catmull-clark" : "loop";
    entry->levels = levels;
    entry->vertices_in = mesh.vertex_count();
    entry->faces_in = mesh.triangles.size();
    entry->cage_vertices = cage.positions.size();
    entry->cage_faces = cage.face_count();
    entry->cage_polygons = cage.polygon_count();
    entry->collapsed_faces = cage.collapsed_faces;
    entry->vertices_out = out.vertex_count();
    entry->faces_out = out.triangles.size();
    entry->normal_fallbacks = fallbacks;
    entry->seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return out;
}

SubdivisionReport subdivide_meshes(std::vector<TriangleMesh>& meshes,
                                   const SubdivisionOptions& options) {
  SubdivisionReport report;
  for (TriangleMesh& mesh : meshes) {
    const int levels = options.levels_override >= 0 && !mesh.is_ground ? options.levels_override
                                                                       : mesh.subdivision;
    SubdivisionReport::Entry entry;
    if (levels <= 0) {
      entry.mesh = mesh.name;
      entry.scheme = "none";
      entry.vertices_in = entry.vertices_out = mesh.vertex_count();
      entry.faces_in = entry.faces_out = mesh.triangles.size();
    } else {
      mesh = subdivide_mesh(mesh, levels, &entry);
    }
    report.entries.push_back(std::move(entry));
  }
  return report;
}

}  // namespace trillium::pipeline::subdivide
