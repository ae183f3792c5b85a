// import_scene and the small pieces around it: the reader dispatch, transforms, the ground,
// tangents, materials and the report.
#include "pipeline/import/scene_import.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "format/conventions/local_frame.h"
#include "pipeline/import/gltf_import.h"
#include "pipeline/import/mesh_readers.h"

namespace trillium::pipeline {
namespace {

std::string lower_extension(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

bool has_textures(const ResolvedMaterial& m) {
  return m.spatially_varying();
}

// The scene's named materials, resolved (textures decoded) on first use.
class MaterialTable {
 public:
  MaterialTable(const scene::Scene& s, std::vector<ResolvedMaterial>& out,
                std::vector<std::filesystem::path>& files)
      : scene_(s), out_(out), files_(files) {}

  uint32_t use(const std::string& name) {
    if (auto it = index_.find(name); it != index_.end()) return it->second;
    ResolvedMaterial r;
    r.desc = scene_.materials.at(name);
    r.base_color = texture(r.desc.base_color_texture, true);
    r.metallic_roughness = texture(r.desc.metallic_roughness_texture, false);
    r.normal = texture(r.desc.normal_texture, false);
    out_.push_back(std::move(r));
    return index_[name] = uint32_t(out_.size() - 1);
  }

 private:
  std::shared_ptr<const image::Image> texture(const std::optional<std::filesystem::path>& file,
                                              bool srgb) {
    if (!file) return nullptr;
    const auto key = std::make_pair(file->string(), srgb);
    if (auto it = cache_.find(key); it != cache_.end()) return it->second;
    auto img = std::make_shared<const image::Image>(image::read_image(*file, srgb));
    files_.push_back(*file);
    cache_[key] = img;
    return img;
  }

  const scene::Scene& scene_;
  std::vector<ResolvedMaterial>& out_;
  std::vector<std::filesystem::path>& files_;
  std::map<std::string, uint32_t> index_;
  std::map<std::pair<std::string, bool>, std::shared_ptr<const image::Image>> cache_;
};

std::string display_name(const std::string& name, const std::filesystem::path& scene_dir) {
  const std::filesystem::path p(name);
  const std::filesystem::path rel = p.lexically_proximate(scene_dir);
  return rel.empty() || rel.string().starts_with("..") ? name : rel.string();
}

}  // namespace

TriangleMesh read_mesh_file(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) detail::fail(file, "", "file not found");
  const std::string ext = lower_extension(file);
  if (ext == ".off") return detail::read_off(file);
  if (ext == ".ply") return detail::read_ply(file);
  if (ext == ".obj") return detail::read_obj(file);
  detail::fail(
      file, "",
      "unsupported mesh format '" + ext + "' (use .obj, .ply, .off, or .gltf/.glb in a scene)");
}

void apply_transform(TriangleMesh& mesh, const glm::dmat4& m) {
  const glm::dmat3 linear(m);
  const glm::dmat3 normal_matrix = glm::transpose(glm::inverse(linear));
  for (glm::vec3& p : mesh.positions) p = glm::vec3(m * glm::dvec4(glm::dvec3(p), 1.0));
  for (glm::vec3& n : mesh.normals) {
    const glm::dvec3 t = normal_matrix * glm::dvec3(n);
    const double len = glm::length(t);
    n = len > 0 ? glm::vec3(t / len) : glm::vec3(0.0f);  // zero stays "missing" for clean_mesh
  }
  const bool mirror = glm::determinant(linear) < 0;
  for (glm::vec4& t : mesh.tangents) {
    const glm::dvec3 d = linear * glm::dvec3(t);
    const double len = glm::length(d);
    t = glm::vec4(len > 0 ? glm::vec3(d / len) : glm::vec3(0.0f), mirror ? -t.w : t.w);
  }
  if (mirror) {
    for (glm::uvec3& f : mesh.triangles) std::swap(f[1], f[2]);
  }
}

TriangleMesh make_ground_mesh(const scene::Ground& g, uint32_t material) {
  TriangleMesh m;
  m.name = "ground";
  const float h = float(g.half_size), y = float(g.height), s = float(g.uv_scale);
  m.positions = {{-h, y, -h}, {-h, y, h}, {h, y, h}, {h, y, -h}};
  m.normals.assign(4, glm::vec3(0, 1, 0));
  for (const glm::vec3& p : m.positions) m.uvs.push_back({p.x / s, p.z / s});
  m.tangents.assign(4, glm::vec4(1, 0, 0, 1));
  m.triangles = {{0, 1, 2}, {0, 2, 3}};  // counter-clockwise seen from +Y
  m.source_face = {0, 0};
  m.quads_source = true;
  m.material = material;
  m.is_ground = true;
  return m;
}

void generate_tangents(TriangleMesh& mesh) {
  const size_t n = mesh.positions.size();
  std::vector<glm::dvec3> tu(n, glm::dvec3(0.0)), tv(n, glm::dvec3(0.0));
  for (const glm::uvec3& f : mesh.triangles) {
    const glm::dvec3 e1 = glm::dvec3(mesh.positions[f[1]]) - glm::dvec3(mesh.positions[f[0]]);
    const glm::dvec3 e2 = glm::dvec3(mesh.positions[f[2]]) - glm::dvec3(mesh.positions[f[0]]);
    const glm::dvec2 d1 = glm::dvec2(mesh.uvs[f[1]]) - glm::dvec2(mesh.uvs[f[0]]);
    const glm::dvec2 d2 = glm::dvec2(mesh.uvs[f[2]]) - glm::dvec2(mesh.uvs[f[0]]);
    const double det = d1.x * d2.y - d2.x * d1.y;
    if (std::fabs(det) < 1e-20) continue;
    // Solve [e1 e2] = [dP/du dP/dv] [d1 d2]; weighting by the face's area (|e1 x e2| / 2) means
    // multiplying the solution by |det| (uv area) times area / uv area, i.e. by sign(det) area.
    const double area = 0.5 * glm::length(glm::cross(e1, e2));
    const glm::dvec3 dpdu = (e1 * d2.y - e2 * d1.y) / det;
    const glm::dvec3 dpdv = (e2 * d1.x - e1 * d2.x) / det;
    for (int k = 0; k < 3; ++k) {
      tu[f[k]] += area * dpdu;
      tv[f[k]] += area * dpdv;
    }
  }
  mesh.tangents.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const glm::dvec3 nrm = glm::normalize(glm::dvec3(mesh.normals[i]));
    glm::dvec3 t = tu[i] - glm::dot(tu[i], nrm) * nrm;
    const double len = glm::length(t);
    if (!(len > 1e-12)) {
      mesh.tangents[i] = glm::vec4(glm::vec3(conventions::any_perpendicular(nrm)), 1.0f);
      continue;
    }
    t /= len;
    // The bitangent cross(N, T) w must point along -dP/dv (up the image).
    const double w = glm::dot(glm::cross(nrm, t), tv[i]) > 0 ? -1.0 : 1.0;
    mesh.tangents[i] = glm::vec4(glm::vec3(t), float(w));
  }
}

std::string ImportReport::summary() const {
  std::ostringstream s;
  for (const Entry& e : entries) {
    s << e.mesh << ": " << e.vertices_out << " vertices";
    if (e.vertices_out != e.vertices_in) s << " (" << e.vertices_in << " before welding)";
    s << ", " << e.faces_out << " triangles";
    if (e.degenerate_faces || e.duplicate_faces) {
      s << " (" << e.faces_in << " read; dropped " << e.degenerate_faces << " zero-area, "
        << e.duplicate_faces << " duplicate)";
    }
    if (e.normals_generated) {
      s << ", normals generated";
    } else if (e.normals_repaired) {
      s << ", " << e.normals_repaired << " normals repaired";
    }
    s << "\n";
  }
  return s.str();
}

LoadedScene import_scene(const scene::Scene& scene) {
  LoadedScene out;
  out.desc = scene;
  std::vector<std::filesystem::path> files;
  if (!scene.file.empty()) files.push_back(scene.file);
  MaterialTable named(scene, out.materials, files);
  const std::filesystem::path dir = scene.file.parent_path();
  auto finish_mesh = [&](TriangleMesh& m, const std::string& label) {
    ImportReport::Entry e;
    e.mesh = label;
    clean_mesh(m, e);
    const ResolvedMaterial& mat = out.materials[m.material];
    if (has_textures(mat) && m.uvs.empty()) {
      throw scene::SceneError(m.name, "",
                              "material \"" + mat.desc.name +
                                  "\" has textures but the mesh has no texture coordinates");
    }
    if (mat.normal && m.tangents.empty()) generate_tangents(m);
    out.report.entries.push_back(e);
    out.meshes.push_back(std::move(m));
  };
  for (const scene::MeshInstance& inst : scene.meshes) {
    const std::string ext = lower_extension(inst.file);
    if (ext == ".gltf" || ext == ".glb") {
      std::optional<uint32_t> override_material;
      if (!inst.material.empty()) override_material = named.use(inst.material);
      std::vector<TriangleMesh> parts;
      detail::import_gltf(inst, override_material, parts, out.materials, files);
      for (TriangleMesh& m : parts) finish_mesh(m, display_name(m.name, dir));
    } else {
      TriangleMesh m = read_mesh_file(inst.file);
      files.push_back(inst.file);
      m.material = named.use(inst.material);
      m.subdivision = inst.subdivision;
      apply_transform(m, inst.transform.matrix());
      finish_mesh(m, display_name(m.name, dir));
    }
  }
  if (scene.ground) {
    TriangleMesh g = make_ground_mesh(*scene.ground, named.use(scene.ground->material));
    ImportReport::Entry e;
    e.mesh = "ground";
    e.vertices_in = e.vertices_out = g.positions.size();
    e.faces_in = e.faces_out = g.triangles.size();
    out.report.entries.push_back(e);
    out.meshes.push_back(std::move(g));
  }
  std::set<std::filesystem::path> seen;
  for (const std::filesystem::path& f : files)
    if (seen.insert(f.lexically_normal()).second) out.inputs.push_back(f.lexically_normal());
  return out;
}

}  // namespace trillium::pipeline
