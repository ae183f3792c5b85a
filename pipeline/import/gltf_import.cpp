// glTF import. TinyGLTF parses the document and loads buffers and images; everything that
// interprets them (accessors with strides, normalisation and sparse substitution, the node
// hierarchy, Draco, materials) is here, so every error can name its glTF JSON pointer.
#include "pipeline/import/gltf_import.h"

#include <dlfcn.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <sstream>

#include <nlohmann/json.hpp>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "format/container/byte_source.h"
#include "format/container/diagnostics.h"
#include "format/container/draco_mesh.h"
#include "format/container/glb.h"
#include "format/image/tonemap.h"
#include "pipeline/import/mesh_readers.h"

namespace trillium::pipeline::detail {
namespace {

using tinygltf::Accessor;
using tinygltf::Model;

struct Context {
  const std::filesystem::path& file;
  const Model& model;
  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    detail::fail(file, where, what);
  }
  template <class T>
  const T& item(const std::vector<T>& list, int index, const char* name,
                const std::string& where) const {
    if (index < 0 || size_t(index) >= list.size()) {
      fail(where, std::string(name) + " index " + std::to_string(index) + " out of range (" +
                      std::to_string(list.size()) + " " + name +
                      (std::string(name) == "mesh" ? "es)" : "s)"));
    }
    return list[size_t(index)];
  }
};

int components_of(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
      return 4;
    default:
      return 0;
  }
}

size_t component_size(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

// One component as float, with glTF's normalisation rules for normalized integer types.
float component(const unsigned char* p, int component_type, bool normalized) {
  auto load = [p](auto v) {
    std::memcpy(&v, p, sizeof(v));
    return v;
  };
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return load(float{});
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      const float v = load(uint8_t{});
      return normalized ? v / 255.0f : v;
    }
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const float v = load(int8_t{});
      return normalized ? std::max(v / 127.0f, -1.0f) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      const float v = load(uint16_t{});
      return normalized ? v / 65535.0f : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      const float v = load(int16_t{});
      return normalized ? std::max(v / 32767.0f, -1.0f) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return float(load(uint32_t{}));
    default:
      return 0.0f;
  }
}

// The bytes of a buffer view, bounds-checked.
const unsigned char* view_bytes(const Context& c, int view_index, const std::string& where,
                                size_t* length, size_t* stride) {
  const tinygltf::BufferView& view = c.item(c.model.bufferViews, view_index, "bufferView", where);
  const std::string vp = "/bufferViews/" + std::to_string(view_index);
  const tinygltf::Buffer& buffer = c.item(c.model.buffers, view.buffer, "buffer", vp + "/buffer");
  if (view.byteOffset > buffer.data.size() ||
      view.byteLength > buffer.data.size() - view.byteOffset) {
    c.fail(vp, "bytes [" + std::to_string(view.byteOffset) + ", " +
                   std::to_string(view.byteOffset + view.byteLength) + ") exceed buffer " +
                   std::to_string(view.buffer) + " (" + std::to_string(buffer.data.size()) +
                   " bytes)");
  }
  *length = view.byteLength;
  if (stride) *stride = view.byteStride;
  return buffer.data.data() + view.byteOffset;
}

// Elements of an accessor as floats, `want` components each (accessor type must match).
std::vector<float> read_floats(const Context& c, int index, int want, const std::string& where) {
  const Accessor& a = c.item(c.model.accessors, index, "accessor", where);
  const std::string ap = "/accessors/" + std::to_string(index);
  const int n = components_of(a.type);
  if (n != want)
    c.fail(ap + "/type",
           "expected " + std::to_string(want) + " components, got " + std::to_string(n));
  const size_t csize = component_size(a.componentType);
  if (csize == 0 || a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
    c.fail(ap + "/componentType", "unsupported component type " + std::to_string(a.componentType));
  }
  std::vector<float> out(a.count * size_t(n), 0.0f);  // no bufferView: zeros (glTF 3.6.2.3)
  if (a.bufferView >= 0) {
    size_t length = 0, stride = 0;
    const unsigned char* base = view_bytes(c, a.bufferView, ap + "/bufferView", &length, &stride);
    const size_t elem = csize * size_t(n);
    if (stride == 0) stride = elem;
    if (a.count > 0 && (a.byteOffset + stride * (a.count - 1) + elem > length)) {
      c.fail(ap, std::to_string(a.count) + " elements of " + std::to_string(elem) +
                     " bytes (stride " + std::to_string(stride) + ") from byte " +
                     std::to_string(a.byteOffset) + " exceed the buffer view's " +
                     std::to_string(length) + " bytes");
    }
    for (size_t i = 0; i < a.count; ++i) {
      const unsigned char* p = base + a.byteOffset + i * stride;
      for (int k = 0; k < n; ++k)
        out[i * n + k] = component(p + k * csize, a.componentType, a.normalized);
    }
  }
  if (a.sparse.isSparse) {
    const size_t count = size_t(std::max(a.sparse.count, 0));
    size_t ilen = 0, vlen = 0;
    const unsigned char* ib = view_bytes(c, a.sparse.indices.bufferView,
                                         ap + "/sparse/indices/bufferView", &ilen, nullptr);
    const unsigned char* vb =
        view_bytes(c, a.sparse.values.bufferView, ap + "/sparse/values/bufferView", &vlen, nullptr);
    const size_t isize = component_size(a.sparse.indices.componentType);
    if (isize == 0 || a.sparse.indices.byteOffset + count * isize > ilen ||
        a.sparse.values.byteOffset + count * csize * n > vlen) {
      c.fail(ap + "/sparse", "sparse indices or values exceed their buffer views");
    }
    for (size_t s = 0; s < count; ++s) {
      const size_t target = size_t(component(ib + a.sparse.indices.byteOffset + s * isize,
                                             a.sparse.indices.componentType, false));
      if (target >= a.count)
        c.fail(ap + "/sparse", "sparse index " + std::to_string(target) + " out of range");
      for (int k = 0; k < n; ++k) {
        out[target * n + k] = component(vb + a.sparse.values.byteOffset + (s * n + k) * csize,
                                        a.componentType, a.normalized);
      }
    }
  }
  return out;
}

std::vector<uint32_t> read_indices(const Context& c, int index, const std::string& where) {
  const Accessor& a = c.item(c.model.accessors, index, "accessor", where);
  const std::string ap = "/accessors/" + std::to_string(index);
  if (a.type != TINYGLTF_TYPE_SCALAR) c.fail(ap + "/type", "indices must be SCALAR");
  const size_t csize = component_size(a.componentType);
  if (a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
      a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
      a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
    c.fail(ap + "/componentType", "indices must be unsigned byte, short or int");
  }
  if (a.bufferView < 0 || a.sparse.isSparse)
    c.fail(ap, "index accessors need a bufferView and no sparse part");
  size_t length = 0, stride = 0;
  const unsigned char* base = view_bytes(c, a.bufferView, ap + "/bufferView", &length, &stride);
  if (stride == 0) stride = csize;
  if (a.count > 0 && a.byteOffset + stride * (a.count - 1) + csize > length) {
    c.fail(ap, "indices exceed the buffer view");
  }
  std::vector<uint32_t> out(a.count);
  for (size_t i = 0; i < a.count; ++i) {
    const unsigned char* p = base + a.byteOffset + i * stride;
    uint32_t v = 0;
    if (csize == 1) v = p[0];
    if (csize == 2) {
      uint16_t s;
      std::memcpy(&s, p, 2);
      v = s;
    }
    if (csize == 4) std::memcpy(&v, p, 4);
    out[i] = v;
  }
  return out;
}

// A decoded Draco primitive and the glTF attribute name -> Draco unique id map.
struct DracoData {
  format::draco_mesh::Mesh mesh;
  std::map<std::string, int> ids;
};

DracoData decode_draco(const Context& c, const tinygltf::Value& ext, const std::string& where) {
  const std::string ep = where + "/extensions/KHR_draco_mesh_compression";
  if (!ext.IsObject() || !ext.Get("bufferView").IsNumber() || !ext.Get("attributes").IsObject()) {
    c.fail(ep, "expected {\"bufferView\": n, \"attributes\": {...}}");
  }
  size_t length = 0;
  const unsigned char* bytes =
      view_bytes(c, ext.Get("bufferView").GetNumberAsInt(), ep + "/bufferView", &length, nullptr);
  DracoData d;
  std::string error;
  if (!format::draco_mesh::decode(bytes, length, &d.mesh, &error)) c.fail(ep, "Draco: " + error);
  const tinygltf::Value& attrs = ext.Get("attributes");
  for (const std::string& name : attrs.Keys()) {
    if (!attrs.Get(name).IsNumber()) c.fail(ep + "/attributes/" + name, "expected an attribute id");
    d.ids[name] = attrs.Get(name).GetNumberAsInt();
  }
  return d;
}

std::vector<float> draco_floats(const Context& c, const DracoData& d, const std::string& name,
                                int want, const std::string& where) {
  const format::draco_mesh::Mesh::Attribute* a = d.mesh.find(uint32_t(d.ids.at(name)));
  if (!a)
    c.fail(where,
           "Draco attribute id " + std::to_string(d.ids.at(name)) + " for " + name + " not found");
  if (a->components < want) {
    c.fail(where, "Draco attribute " + name + " has " + std::to_string(a->components) +
                      " components, need " + std::to_string(want));
  }
  std::vector<float> out(size_t(d.mesh.points) * want);
  for (size_t i = 0; i < d.mesh.points; ++i) {
    for (int k = 0; k < want; ++k) out[i * want + k] = a->values[i * a->components + k];
  }
  return out;
}

glm::dmat4 node_matrix(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) {
    glm::dmat4 m;
    std::copy(n.matrix.begin(), n.matrix.end(), glm::value_ptr(m));
    return m;
  }
  glm::dmat4 m(1.0);
  if (n.rotation.size() == 4) {
    m = glm::mat4_cast(
        glm::normalize(glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2])));
  }
  if (n.scale.size() == 3) {
    for (int k = 0; k < 3; ++k) m[k] *= n.scale[k];
  }
  if (n.translation.size() == 3)
    m[3] = glm::dvec4(n.translation[0], n.translation[1], n.translation[2], 1.0);
  return m;
}

std::shared_ptr<const image::Image> decode_texture(
    const Context& c, int texture, bool srgb, const std::string& where,
    std::map<std::pair<int, bool>, std::shared_ptr<const image::Image>>& cache) {
  const tinygltf::Texture& t = c.item(c.model.textures, texture, "texture", where + "/index");
  const std::string tp = "/textures/" + std::to_string(texture);
  const tinygltf::Image& src = c.item(c.model.images, t.source, "image", tp + "/source");
  if (auto it = cache.find({t.source, srgb}); it != cache.end()) return it->second;
  const std::string ip = "/images/" + std::to_string(t.source);
  const int comp = src.component;
  const int bytes_per = src.bits == 16 ? 2 : 1;
  if (src.image.empty() || comp < 1 || comp > 4 || (src.bits != 8 && src.bits != 16) ||
      src.image.size() != size_t(src.width) * src.height * comp * bytes_per) {
    c.fail(ip, "the image could not be decoded (" +
                   (src.mimeType.empty() ? src.uri : src.mimeType) + ")");
  }
  const int out_c = comp == 2 ? 4 : comp;
  auto img = std::make_shared<image::Image>(src.width, src.height, out_c);
  for (size_t p = 0; p < img->pixel_count(); ++p) {
    float v[4];
    for (int k = 0; k < comp; ++k) {
      const size_t at = (p * comp + k) * bytes_per;
      v[k] = bytes_per == 2 ? float(src.image[at] | (src.image[at + 1] << 8)) / 65535.0f
                            : src.image[at] / 255.0f;
    }
    const bool alpha = comp == 2 || comp == 4;
    const int colour = alpha ? comp - 1 : comp;
    for (int k = 0; k < colour; ++k) v[k] = srgb ? image::srgb_to_linear(v[k]) : v[k];
    float* dst = &img->data[p * out_c];
    if (comp == 2) {
      dst[0] = dst[1] = dst[2] = v[0];
      dst[3] = v[1];
    } else {
      for (int k = 0; k < comp; ++k) dst[k] = v[k];
    }
  }
  cache[{t.source, srgb}] = img;
  return img;
}

ResolvedMaterial gltf_material(
    const Context& c, int index,
    std::map<std::pair<int, bool>, std::shared_ptr<const image::Image>>& cache) {
  ResolvedMaterial r;
  r.desc.type = scene::MaterialType::kMetallicRoughness;
  if (index < 0) {  // glTF's default material
    r.desc.name = c.file.filename().string() + "#default";
    r.desc.base_color = glm::dvec3(1.0);
    r.desc.metallic = 1.0;
    r.desc.roughness = 1.0;
    return r;
  }
  const tinygltf::Material& m = c.model.materials[size_t(index)];
  const std::string mp = "/materials/" + std::to_string(index);
  r.desc.name =
      m.name.empty() ? c.file.filename().string() + "#materials/" + std::to_string(index) : m.name;
  r.desc.json_pointer = mp;
  const auto& pbr = m.pbrMetallicRoughness;
  if (pbr.baseColorFactor.size() >= 3)
    r.desc.base_color = {pbr.baseColorFactor[0], pbr.baseColorFactor[1], pbr.baseColorFactor[2]};
  r.desc.metallic = pbr.metallicFactor;
  r.desc.roughness = pbr.roughnessFactor;
  auto texture =
      [&](int tex, int texcoord, bool srgb, const std::string& where,
          std::optional<std::filesystem::path>& path) -> std::shared_ptr<const image::Image> {
    if (tex < 0) return nullptr;
    if (texcoord != 0)
      c.fail(where + "/texCoord",
             "TEXCOORD_" + std::to_string(texcoord) + ": only TEXCOORD_0 is supported");
    auto img = decode_texture(c, tex, srgb, where, cache);
    const tinygltf::Image& src = c.model.images[size_t(c.model.textures[size_t(tex)].source)];
    path = !src.uri.empty() && src.uri.rfind("data:", 0) != 0
               ? scene::gltf_uri_path(c.file, src.uri)
               : std::filesystem::path(c.file.string() + "#images/" +
                                       std::to_string(c.model.textures[size_t(tex)].source));
    return img;
  };
  r.base_color = texture(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord, true,
                         mp + "/pbrMetallicRoughness/baseColorTexture", r.desc.base_color_texture);
  r.metallic_roughness = texture(
      pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord, false,
      mp + "/pbrMetallicRoughness/metallicRoughnessTexture", r.desc.metallic_roughness_texture);
  r.normal = texture(m.normalTexture.index, m.normalTexture.texCoord, false, mp + "/normalTexture",
                     r.desc.normal_texture);
  r.desc.normal_scale = m.normalTexture.scale;
  return r;
}

struct Importer {
  const Context& c;
  const scene::MeshInstance& instance;
  std::optional<uint32_t> override_material;
  std::vector<TriangleMesh>& meshes;
  std::vector<ResolvedMaterial>& materials;
  const std::map<std::pair<int, int>, int>& draco_indices;  // (mesh, primitive) -> accessor
  std::map<int, uint32_t> material_index;  // glTF material (-1: default) -> materials[]
  std::map<std::pair<int, bool>, std::shared_ptr<const image::Image>> textures;

  uint32_t material_of(int gltf_index, const std::string& where) {
    if (override_material) return *override_material;
    if (gltf_index >= 0) c.item(c.model.materials, gltf_index, "material", where);
    auto it = material_index.find(gltf_index);
    if (it != material_index.end()) return it->second;
    materials.push_back(gltf_material(c, gltf_index, textures));
    return material_index[gltf_index] = uint32_t(materials.size() - 1);
  }

  void primitive(int node, int mesh_index, int p, const glm::dmat4& world) {
    const tinygltf::Primitive& prim = c.model.meshes[size_t(mesh_index)].primitives[size_t(p)];
    const std::string where =
        "/meshes/" + std::to_string(mesh_index) + "/primitives/" + std::to_string(p);
    const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      return;  // points and lines have no surface to light
    }
    auto pos_it = prim.attributes.find("POSITION");
    if (pos_it == prim.attributes.end()) c.fail(where + "/attributes", "no POSITION attribute");
    TriangleMesh m;
    m.name = c.file.string() + "#node/" + std::to_string(node) + "/mesh/" +
             std::to_string(mesh_index) + "/primitive/" + std::to_string(p);
    m.subdivision = instance.subdivision;
    m.material = material_of(prim.material, where + "/material");

    std::optional<DracoData> draco;
    if (auto e = prim.extensions.find("KHR_draco_mesh_compression"); e != prim.extensions.end()) {
      draco = decode_draco(c, e->second, where);
    }
    // Attribute values: from Draco when the extension lists the attribute, else the accessor.
    auto attribute = [&](const char* name, int want) -> std::vector<float> {
      auto it = prim.attributes.find(name);
      if (it == prim.attributes.end()) return {};
      const std::string ap = where + "/attributes/" + name;
      if (draco && draco->ids.count(name)) {
        std::vector<float> v = draco_floats(c, *draco, name, want, ap);
        const Accessor& a = c.item(c.model.accessors, it->second, "accessor", ap);
        if (a.count != v.size() / want) {
          c.fail(ap, "accessor count " + std::to_string(a.count) +
                         " differs from the Draco point count " + std::to_string(v.size() / want));
        }
        return v;
      }
      return read_floats(c, it->second, want, ap);
    };
    const std::vector<float> pos = attribute("POSITION", 3);
    const std::vector<float> nor = attribute("NORMAL", 3);
    const std::vector<float> uv = attribute("TEXCOORD_0", 2);
    const std::vector<float> tan = attribute("TANGENT", 4);
    const size_t n = pos.size() / 3;
    auto check = [&](const std::vector<float>& v, int k, const char* name) {
      if (!v.empty() && v.size() != n * k) {
        c.fail(where + "/attributes/" + name, std::string(name) + " has " +
                                                  std::to_string(v.size() / k) +
                                                  " elements, POSITION " + std::to_string(n));
      }
    };
    check(nor, 3, "NORMAL");
    check(uv, 2, "TEXCOORD_0");
    check(tan, 4, "TANGENT");
    m.positions.resize(n);
    for (size_t i = 0; i < n; ++i) m.positions[i] = {pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]};
    if (!nor.empty()) {
      m.normals.resize(n);
      for (size_t i = 0; i < n; ++i) m.normals[i] = {nor[3 * i], nor[3 * i + 1], nor[3 * i + 2]};
    }
    if (!uv.empty()) {
      m.uvs.resize(n);
      for (size_t i = 0; i < n; ++i) m.uvs[i] = {uv[2 * i], uv[2 * i + 1]};
    }
    if (!tan.empty()) {
      m.tangents.resize(n);
      for (size_t i = 0; i < n; ++i)
        m.tangents[i] = {tan[4 * i], tan[4 * i + 1], tan[4 * i + 2], tan[4 * i + 3]};
    }

    std::vector<uint32_t> idx;
    if (draco) {
      idx = draco->mesh.indices;
      if (auto it = draco_indices.find({mesh_index, p}); it != draco_indices.end()) {
        const Accessor& a = c.item(c.model.accessors, it->second, "accessor", where + "/indices");
        if (a.count != idx.size()) {
          c.fail(where + "/indices", "accessor count " + std::to_string(a.count) +
                                         " differs from the " + std::to_string(idx.size()) +
                                         " decoded Draco indices");
        }
      }
    } else if (prim.indices >= 0) {
      idx = read_indices(c, prim.indices, where + "/indices");
    } else {
      idx.resize(n);
      for (size_t i = 0; i < n; ++i) idx[i] = uint32_t(i);
    }
    for (size_t i = 0; i < idx.size(); ++i) {
      if (idx[i] >= n) {
        c.fail(where + "/indices", "index " + std::to_string(i) + ": vertex " +
                                       std::to_string(idx[i]) + " out of range (" +
                                       std::to_string(n) + " vertices)");
      }
    }
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      if (idx.size() % 3)
        c.fail(where + "/indices", std::to_string(idx.size()) + " indices is not a multiple of 3");
      for (size_t i = 0; i + 2 < idx.size(); i += 3)
        m.triangles.push_back({idx[i], idx[i + 1], idx[i + 2]});
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      // glTF 3.7.2.1: triangle i is (p_i, p_{i+1+i%2}, p_{i+2-i%2}), keeping the winding.
      for (size_t i = 0; i + 2 < idx.size(); ++i) {
        m.triangles.push_back({idx[i], idx[i + 1 + i % 2], idx[i + 2 - i % 2]});
      }
    } else {
      for (size_t i = 1; i + 1 < idx.size(); ++i)
        m.triangles.push_back({idx[0], idx[i], idx[i + 1]});
    }
    if (m.triangles.empty()) c.fail(where, "the primitive has no triangles");
    apply_transform(m, world);
    meshes.push_back(std::move(m));
  }

  void node(int index, const glm::dmat4& parent, std::set<int>& on_path, const std::string& where) {
    const tinygltf::Node& n = c.item(c.model.nodes, index, "node", where);
    const glm::dmat4 world = parent * node_matrix(n);
    if (n.mesh >= 0) {
      const tinygltf::Mesh& mesh =
          c.item(c.model.meshes, n.mesh, "mesh", "/nodes/" + std::to_string(index) + "/mesh");
      for (size_t p = 0; p < mesh.primitives.size(); ++p) primitive(index, n.mesh, int(p), world);
    }
    for (size_t k = 0; k < n.children.size(); ++k) {
      const int child = n.children[k];
      const std::string cw = "/nodes/" + std::to_string(index) + "/children/" + std::to_string(k);
      if (!on_path.insert(child).second) c.fail(cw, "the node hierarchy has a cycle");
      node(child, world, on_path, cw);
      on_path.erase(child);
    }
  }
};

// TinyGLTF must be Debian's libtinygltf, the build this file was compiled against: Debian's
// Draco bundles another (see format/container/draco_mesh.h), and a program that links libdraco.so
// or the wrong part of libdraco.a may bind tinygltf's names to it, with a different class layout.
// That would fail in confusing ways (a null FS callback, or worse), so it is checked and named.
void check_tinygltf_binding(const std::filesystem::path& file) {
  Dl_info info{};
  const bool found =
      dladdr(reinterpret_cast<void*>(&tinygltf::ReadWholeFile), &info) != 0 && info.dli_fname;
  const std::string where = found ? info.dli_fname : "an unknown object";
  if (where.find("libtinygltf") == std::string::npos) {
    fail(file, "",
         "TinyGLTF is bound to " + where +
             " instead of Debian's libtinygltf (Draco's bundled copy?): a link-order problem, "
             "see format/container/draco_mesh.h");
  }
}

// Loads the file with TinyGLTF. TinyGLTF 2.7 rejects an index accessor without a bufferView,
// which is how KHR_draco_mesh_compression describes decoded indices; so for Draco primitives
// the "indices" reference is taken out of the JSON first (and remembered: its accessor count
// is checked against the decoded mesh), and the document is loaded from memory.
void load_model(const std::filesystem::path& file, tinygltf::Model& model,
                std::map<std::pair<int, int>, int>& draco_indices) {
  check_tinygltf_binding(file);
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string bytes = ss.str();
  if (!in) fail(file, "", "cannot read the file");
  const bool glb = bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0;
  std::string json_text = bytes;
  std::span<const uint8_t> bin;  // the BIN chunk's data (GLB only)
  if (glb) {
    const std::span<const uint8_t> all(reinterpret_cast<const uint8_t*>(bytes.data()),
                                       bytes.size());
    // TinyGLTF reads the file itself; only the layout matters here, not the findings.
    format::Diagnostics findings(file.string(), format::Diagnostics::Mode::kCollect);
    const std::optional<format::GlbLayout> layout =
        format::parse_glb(*format::borrowed_source(all), findings);
    if (!layout) {
      fail(file, "byte 12", "malformed GLB: the first chunk must be JSON and fit the file");
    }
    json_text = bytes.substr(layout->json_offset, layout->json_length);
    if (layout->has_bin) bin = all.subspan(layout->bin_offset, layout->bin_length);
  }
  nlohmann::json doc = nlohmann::json::parse(json_text, nullptr, false);
  bool changed = false;
  if (doc.is_object() && doc.contains("meshes") && doc["meshes"].is_array()) {
    for (size_t m = 0; m < doc["meshes"].size(); ++m) {
      nlohmann::json& mesh = doc["meshes"][m];
      if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array())
        continue;
      for (size_t p = 0; p < mesh["primitives"].size(); ++p) {
        nlohmann::json& prim = mesh["primitives"][p];
        if (!prim.is_object() || !prim.contains("indices") || !prim["indices"].is_number_integer())
          continue;
        if (!prim.contains("extensions") || !prim["extensions"].is_object() ||
            !prim["extensions"].contains("KHR_draco_mesh_compression")) {
          continue;
        }
        draco_indices[{int(m), int(p)}] = prim["indices"].get<int>();
        prim.erase("indices");
        changed = true;
      }
    }
  }
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  bool ok = false;
  if (!changed) {
    ok = glb ? loader.LoadBinaryFromFile(&model, &err, &warn, file.string())
             : loader.LoadASCIIFromFile(&model, &err, &warn, file.string());
  } else {
    std::string text = doc.dump();
    const std::string base_dir = file.parent_path().string();
    if (glb) {
      const std::vector<uint8_t> out = format::make_glb(text, bin);
      ok = loader.LoadBinaryFromMemory(&model, &err, &warn, out.data(), unsigned(out.size()),
                                       base_dir);
    } else {
      ok = loader.LoadASCIIFromString(&model, &err, &warn, text.data(), unsigned(text.size()),
                                      base_dir);
    }
  }
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    fail(file, "", "cannot load glTF: " + (err.empty() ? std::string("unknown error") : err));
  }
}

}  // namespace

void import_gltf(const scene::MeshInstance& instance, std::optional<uint32_t> override_material,
                 std::vector<TriangleMesh>& meshes, std::vector<ResolvedMaterial>& materials,
                 std::vector<std::filesystem::path>& files) {
  const std::filesystem::path& file = instance.file;
  tinygltf::Model model;
  std::map<std::pair<int, int>, int> draco_indices;
  load_model(file, model, draco_indices);
  files.push_back(file);
  auto external = [&](const std::string& uri) {
    if (!uri.empty() && uri.rfind("data:", 0) != 0)
      files.push_back(scene::gltf_uri_path(file, uri));
  };
  for (const tinygltf::Buffer& b : model.buffers) external(b.uri);
  for (const tinygltf::Image& i : model.images) external(i.uri);
  for (const std::string& required : model.extensionsRequired) {
    if (required != "KHR_draco_mesh_compression" && required != "KHR_materials_emissive_strength") {
      fail(file, "/extensionsRequired", "required extension " + required + " is not supported");
    }
  }
  const Context c{file, model};
  Importer imp{c, instance, override_material, meshes, materials, draco_indices, {}, {}};
  const size_t first = meshes.size();
  const glm::dmat4 base = instance.transform.matrix();
  std::vector<int> roots;
  if (!model.scenes.empty()) {
    const int s = model.defaultScene >= 0 ? model.defaultScene : 0;
    roots = c.item(model.scenes, s, "scene", "/scene").nodes;
  } else {
    std::vector<bool> child(model.nodes.size(), false);
    for (const auto& n : model.nodes) {
      for (int k : n.children) {
        if (k >= 0 && size_t(k) < child.size()) child[size_t(k)] = true;
      }
    }
    for (size_t i = 0; i < model.nodes.size(); ++i) {
      if (!child[i]) roots.push_back(int(i));
    }
  }
  for (size_t r = 0; r < roots.size(); ++r) {
    std::set<int> on_path{roots[r]};
    imp.node(roots[r], base, on_path,
             "/scenes/" + std::to_string(std::max(model.defaultScene, 0)) + "/nodes/" +
                 std::to_string(r));
  }
  if (meshes.size() == first)
    fail(file, "", "the mesh is empty: the scene has no triangle primitives");
}

}  // namespace trillium::pipeline::detail
