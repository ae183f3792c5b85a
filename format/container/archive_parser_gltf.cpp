// The glTF core of an archive, apart from the extension: asset, extensionsUsed/Required, the
// buffer, bufferViews, accessors, materials, meshes with their KHR_draco_mesh_compression
// payloads, nodes and scenes. Where a core object carries TRILLIUM_prt_relighting, its parser
// hands the object to archive_parser_extension.cpp.
#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "format/container/archive_parser.h"
#include "format/container/archive_parser_json.h"
#include "format/container/json_io.h"
#include "format/container/json_schema.h"
#include "format/container/limits.h"

namespace trillium::format::detail {
namespace {

using nlohmann::json;

int components_of(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4") return 4;
  if (type == "MAT2") return 4;
  if (type == "MAT3") return 9;
  if (type == "MAT4") return 16;
  return 0;
}

uint32_t component_bytes(uint32_t t) {
  switch (t) {
    case 5120:
    case 5121:
      return 1;
    case 5122:
    case 5123:
      return 2;
    case 5125:
    case 5126:
      return 4;
    default:
      return 0;
  }
}

}  // namespace

bool ArchiveParser::parse_core(Diagnostics& diag) {
  parse_asset(diag);
  parse_extension_lists(diag);
  parse_buffers(diag);
  parse_buffer_views(diag);
  parse_accessors(diag);
  parse_materials(diag);
  parse_meshes(diag);
  parse_nodes(diag);
  return true;
}

void ArchiveParser::parse_asset(Diagnostics& diag) {
  JsonFields f(diag);
  const json& root = p_.json;
  if (const json* asset = f.object(root, "asset", "", true)) {
    std::string version;
    if (f.string(*asset, "version", "/asset", true, &version)) {
      int major = 0, minor = 0;
      if (!parse_version(version, &major, &minor) || major != 2) {
        diag.report("TRL_GLTF_ASSET", "/asset/version",
                    "glTF version '" + version + "'; archives are glTF 2.x");
      }
    } else if (!asset->contains("version")) {
      // JsonFields reported the missing member under its own code; asset.version is what a
      // glTF needs first, so name it as such too.
    }
    std::string min_version;
    if (f.string(*asset, "minVersion", "/asset", false, &min_version) && !min_version.empty()) {
      int major = 0, minor = 0;
      if (!parse_version(min_version, &major, &minor) || major != 2 || minor != 0) {
        diag.report("TRL_GLTF_ASSET", "/asset/minVersion",
                    "minVersion '" + min_version + "' is beyond the glTF 2.0 this reader knows");
      }
    }
  } else if (!root.contains("asset")) {
    diag.report("TRL_GLTF_ASSET", "/asset", "the glTF has no asset object");
  }
}

void ArchiveParser::parse_extension_lists(Diagnostics& diag) {
  JsonFields f(diag);
  const json& root = p_.json;
  std::set<std::string> used, required;
  auto names = [&](const char* key, std::set<std::string>& out) {
    if (const json* a = f.array(root, key, "", false, 1024)) {
      for (size_t i = 0; i < a->size(); ++i) {
        if (!(*a)[i].is_string()) {
          diag.report("TRL_JSON_TYPE", json_pointer(std::string("/") + key, i),
                      "expected a string");
        } else {
          out.insert((*a)[i].get<std::string>());
        }
      }
    }
  };
  names("extensionsUsed", used);
  names("extensionsRequired", required);
  size_t index = 0;
  for (const std::string& r : required) {
    const std::string ptr = json_pointer("/extensionsRequired", index++);
    if (!used.count(r)) {
      diag.report("TRL_EXTENSION_UNDECLARED", ptr,
                  "'" + r + "' is required but not listed in extensionsUsed");
    }
    if (r == kExtensionName) {
      diag.report("TRL_EXTENSION_REQUIRED", ptr,
                  std::string(kExtensionName) +
                      " must not be required: other viewers show the fallback material");
    } else if (r != kDraco) {
      diag.report("TRL_EXTENSION_UNSUPPORTED", ptr,
                  "required extension '" + r + "' is not supported by this reader");
    }
  }
  draco_required_ = required.count(kDraco) > 0;
  used_ = used;
}

void ArchiveParser::parse_buffers(Diagnostics& diag) {
  JsonFields f(diag);
  const json& root = p_.json;
  uint64_t buffer_length = 0;
  bool buffer_ok = false;
  if (const json* buffers = f.array(root, "buffers", "", false, 1024)) {
    if (buffers->size() > 1) {
      diag.report(
          "TRL_GLTF_BUFFER", "/buffers",
          std::to_string(buffers->size()) + " buffers; an archive has one, the GLB BIN chunk");
    }
    if (!buffers->empty()) {
      const json& b = (*buffers)[0];
      if (!b.is_object()) {
        diag.report("TRL_JSON_TYPE", "/buffers/0", "expected an object");
      } else {
        int64_t len = 0;
        if (b.contains("uri")) {
          diag.report("TRL_GLTF_BUFFER", "/buffers/0/uri",
                      "buffer 0 has a uri; an archive's data is in the GLB BIN chunk");
        } else if (!p_.glb.has_bin) {
          diag.report("TRL_GLTF_BUFFER", "/buffers/0",
                      "buffer 0 needs a GLB BIN chunk, and there is none");
        } else if (f.integer(b, "byteLength", "/buffers/0", true, 1, int64_t{1} << 40, &len)) {
          const uint64_t l = static_cast<uint64_t>(len);
          if (l > p_.glb.bin_length || p_.glb.bin_length - l > 3) {
            diag.report("TRL_GLTF_BUFFER", "/buffers/0/byteLength",
                        "byteLength " + std::to_string(l) + " does not match the BIN chunk of " +
                            std::to_string(p_.glb.bin_length) +
                            " bytes (it may be at most 3 bytes shorter)");
          } else {
            buffer_ok = true;
            buffer_length = l;
            // Padding after the buffer must be zeros.
            uint8_t pad[3] = {};
            const size_t n = static_cast<size_t>(p_.glb.bin_length - l);
            if (n > 0 && source_->read(p_.glb.bin_offset + l, {pad, n}) &&
                std::any_of(pad, pad + n, [](uint8_t c) { return c != 0; })) {
              diag.report("TRL_GLB_PADDING", "", "BIN chunk padding is not zeros",
                          p_.glb.bin_offset + l);
            }
          }
        }
      }
    }
  }
  buffer_ok_ = buffer_ok;
  buffer_length_ = buffer_length;
}

void ArchiveParser::parse_buffer_views(Diagnostics& diag) {
  JsonFields f(diag);
  const json* views = f.array(p_.json, "bufferViews", "", false, limits::kMaxBufferViews);
  if (!views) return;
  const size_t buffer_count =
      p_.json.contains("buffers") && p_.json["buffers"].is_array() ? p_.json["buffers"].size() : 0;
  p_.views.resize(views->size());
  for (size_t i = 0; i < views->size(); ++i) {
    const std::string ptr = json_pointer("/bufferViews", i);
    const json& v = (*views)[i];
    BufferViewInfo& info = p_.views[i];
    if (!v.is_object()) {
      diag.report("TRL_JSON_TYPE", ptr, "expected an object");
      continue;
    }
    int64_t buffer = -1, offset = 0, length = 0, stride = 0;
    bool ok = f.integer(v, "buffer", ptr, true, 0, INT64_MAX, &buffer);
    if (ok && static_cast<uint64_t>(buffer) >= buffer_count) {
      diag.report("TRL_GLTF_INDEX", ptr + "/buffer",
                  "buffer " + std::to_string(buffer) + " of " + std::to_string(buffer_count));
      ok = false;
    }
    ok &= f.integer(v, "byteOffset", ptr, false, 0, int64_t{1} << 40, &offset);
    ok &= f.integer(v, "byteLength", ptr, true, 1, int64_t{1} << 40, &length);
    if (v.contains("byteStride")) {
      if (f.integer(v, "byteStride", ptr, false, 0, 1024, &stride) &&
          (stride < 4 || stride > 252 || stride % 4 != 0)) {
        diag.report("TRL_BUFFER_VIEW_STRIDE", ptr + "/byteStride",
                    "byteStride " + std::to_string(stride) + " is not a multiple of 4 in 4..252");
        ok = false;
      }
    }
    if (ok && buffer == 0 && buffer_ok_ &&
        static_cast<uint64_t>(offset) + static_cast<uint64_t>(length) > buffer_length_) {
      diag.report("TRL_BUFFER_VIEW_BOUNDS", ptr,
                  "bytes [" + std::to_string(offset) + ", " + std::to_string(offset + length) +
                      ") lie outside buffer 0 of " + std::to_string(buffer_length_) + " bytes");
      ok = false;
    }
    info.usable = ok && buffer == 0 && buffer_ok_;
    info.offset = p_.glb.bin_offset + static_cast<uint64_t>(offset);
    info.length = static_cast<uint64_t>(length);
    info.decoded_length = info.length;
    info.stride = static_cast<uint32_t>(stride);
    if (const json* ext = extension_of(v, kExtensionName)) {
      parse_buffer_view_extension(*ext, ptr + "/extensions/" + kExtensionName, info, diag);
    }
  }
}

void ArchiveParser::parse_accessors(Diagnostics& diag) {
  JsonFields f(diag);
  const json* accessors = f.array(p_.json, "accessors", "", false, limits::kMaxAccessors);
  if (!accessors) return;
  p_.accessors.resize(accessors->size());
  for (size_t i = 0; i < accessors->size(); ++i) {
    const std::string ptr = json_pointer("/accessors", i);
    const json& a = (*accessors)[i];
    AccessorInfo& info = p_.accessors[i];
    if (!a.is_object()) {
      diag.report("TRL_JSON_TYPE", ptr, "expected an object");
      continue;
    }
    int64_t view = -1, offset = 0, type_code = 0, count = 0;
    bool ok = f.integer(a, "componentType", ptr, true, 0, 100000, &type_code);
    if (ok && component_bytes(static_cast<uint32_t>(type_code)) == 0) {
      diag.report("TRL_GLTF_ACCESSOR", ptr + "/componentType",
                  "componentType " + std::to_string(type_code) + " is not a glTF component type");
      ok = false;
    }
    std::string type;
    if (f.string(a, "type", ptr, true, &type) && components_of(type) == 0) {
      diag.report("TRL_GLTF_ACCESSOR", ptr + "/type", "type '" + type + "' is not a glTF type");
      ok = false;
    }
    if (f.integer(a, "count", ptr, true, 0, INT64_MAX, &count) &&
        (count < 1 || static_cast<uint64_t>(count) > 3 * limits::kMaxTriangles)) {
      diag.report("TRL_GLTF_ACCESSOR", ptr + "/count",
                  "count " + std::to_string(count) + " outside 1.." +
                      std::to_string(3 * limits::kMaxTriangles));
      ok = false;
    }
    ok &= f.integer(a, "byteOffset", ptr, false, 0, int64_t{1} << 40, &offset);
    const int comps = components_of(type);
    for (const char* key : {"min", "max"}) {
      if (const json* m = f.array(a, key, ptr, false, 16)) {
        std::vector<double>& out = key[1] == 'i' ? info.min : info.max;
        if (static_cast<int>(m->size()) != comps) {
          diag.report("TRL_GLTF_ACCESSOR", ptr + "/" + key,
                      std::to_string(m->size()) + " values for a " + type + " accessor");
          ok = false;
        }
        for (size_t k = 0; k < m->size(); ++k) {
          if (!(*m)[k].is_number()) {
            diag.report("TRL_JSON_TYPE", json_pointer(ptr + "/" + key, k), "expected a number");
            ok = false;
          } else {
            out.push_back((*m)[k].get<double>());
          }
        }
      }
    }
    if (a.contains("bufferView")) {
      if (f.integer(a, "bufferView", ptr, false, 0, INT64_MAX, &view)) {
        if (static_cast<uint64_t>(view) >= p_.views.size()) {
          diag.report(
              "TRL_GLTF_INDEX", ptr + "/bufferView",
              "bufferView " + std::to_string(view) + " of " + std::to_string(p_.views.size()));
          ok = false;
        } else if (ok) {
          const BufferViewInfo& bv = p_.views[view];
          const uint32_t cb = component_bytes(static_cast<uint32_t>(type_code));
          const uint64_t element = uint64_t{cb} * comps;
          const uint64_t stride = bv.stride ? bv.stride : element;
          if (offset % cb != 0 || (bv.offset - p_.glb.bin_offset + offset) % cb != 0) {
            diag.report(
                "TRL_GLTF_ACCESSOR", ptr + "/byteOffset",
                "accessor data is not aligned to its " + std::to_string(cb) + "-byte components");
            ok = false;
          }
          if (stride < element) {
            diag.report("TRL_GLTF_ACCESSOR", ptr,
                        "byteStride " + std::to_string(stride) + " is smaller than the element (" +
                            std::to_string(element) + " bytes)");
            ok = false;
          } else if (static_cast<uint64_t>(offset) + stride * (count - 1) + element > bv.length) {
            diag.report("TRL_GLTF_ACCESSOR", ptr,
                        std::to_string(count) + " elements from byte " + std::to_string(offset) +
                            " run past the end of bufferView " + std::to_string(view) + " (" +
                            std::to_string(bv.length) + " bytes)");
            ok = false;
          }
        }
      }
    }
    info.usable = ok;
    info.buffer_view = view;
    info.component_type = static_cast<uint32_t>(type_code);
    info.components = comps;
    info.type = type;
    info.count = static_cast<uint64_t>(count);
  }
}

void ArchiveParser::parse_materials(Diagnostics& diag) {
  JsonFields f(diag);
  const json* materials = f.array(p_.json, "materials", "", false, limits::kMaxMaterials);
  if (!materials) return;
  p_.materials.resize(materials->size());
  for (size_t i = 0; i < materials->size(); ++i) {
    const std::string ptr = json_pointer("/materials", i);
    const json& m = (*materials)[i];
    Material& out = p_.materials[i].material;
    // glTF defaults (the archive writer always writes the factors).
    out.base_color = glm::vec3(1.0f);
    out.metallic = 1.0f;
    out.roughness = 1.0f;
    if (!m.is_object()) {
      diag.report("TRL_JSON_TYPE", ptr, "expected an object");
      continue;
    }
    f.string(m, "name", ptr, false, &out.name);
    if (const json* pbr = f.object(m, "pbrMetallicRoughness", ptr, false)) {
      const std::string pptr = ptr + "/pbrMetallicRoughness";
      if (const json* c = f.array(*pbr, "baseColorFactor", pptr, false, 4)) {
        if (c->size() != 4) {
          diag.report("TRL_JSON_TYPE", pptr + "/baseColorFactor", "expected 4 numbers");
        } else {
          for (int k = 0; k < 4; ++k) {
            const json& x = (*c)[k];
            if (!x.is_number() || x.get<double>() < 0.0 || x.get<double>() > 1.0) {
              diag.report("TRL_JSON_TYPE", json_pointer(pptr + "/baseColorFactor", k),
                          "expected a number in [0, 1]");
            } else if (k < 3) {
              out.base_color[k] = x.get<float>();
            }
          }
        }
      }
      for (const char* key : {"metallicFactor", "roughnessFactor"}) {
        double v = key[0] == 'm' ? out.metallic : out.roughness;
        if (f.number(*pbr, key, pptr, false, &v)) {
          if (v < 0.0 || v > 1.0) {
            diag.report("TRL_JSON_TYPE", pptr + "/" + key, "expected a number in [0, 1]");
          } else {
            (key[0] == 'm' ? out.metallic : out.roughness) = static_cast<float>(v);
          }
        }
      }
    }
    if (const json* ext = extension_of(m, kExtensionName)) {
      parse_material_extension(*ext, ptr + "/extensions/" + kExtensionName, out, diag);
    }
  }
}

void ArchiveParser::parse_meshes(Diagnostics& diag) {
  JsonFields f(diag);
  const json* meshes = f.array(p_.json, "meshes", "", false, limits::kMaxMeshes);
  if (!meshes) return;
  for (size_t m = 0; m < meshes->size(); ++m) {
    const std::string mptr = json_pointer("/meshes", m);
    const json& mesh = (*meshes)[m];
    if (!mesh.is_object()) {
      diag.report("TRL_JSON_TYPE", mptr, "expected an object");
      continue;
    }
    std::string name;
    f.string(mesh, "name", mptr, false, &name);
    const json* prims = f.array(mesh, "primitives", mptr, true, limits::kMaxPrimitivesPerMesh);
    if (!prims) continue;
    for (size_t k = 0; k < prims->size(); ++k) {
      p_.primitives.push_back(
          parse_primitive((*prims)[k], json_pointer(mptr + "/primitives", k), name, diag));
    }
  }
}

// Every check runs whatever an earlier one found, so the validator reports them all; the
// attribute checks need consistent references and run only when everything before passed.
PrimitiveInfo ArchiveParser::parse_primitive(const json& prim, std::string pointer,
                                             std::string name, Diagnostics& diag) const {
  PrimitiveInfo info;
  info.pointer = std::move(pointer);
  info.name = std::move(name);
  const std::string& ptr = info.pointer;
  if (!prim.is_object()) {
    diag.report("TRL_JSON_TYPE", ptr, "expected an object");
    return info;
  }
  JsonFields f(diag);
  bool ok = parse_primitive_attributes(prim, info, diag);
  ok &= read_index(f, diag, prim, "indices", ptr, p_.accessors.size(), false, &info.indices);
  ok &= read_index(f, diag, prim, "material", ptr, p_.materials.size(), false, &info.material);
  ok &= check_primitive_mode(prim, info, diag);
  const json* draco = extension_of(prim, kDraco);
  ok &= parse_draco_extension(draco, info, diag);
  ok &= parse_primitive_extension(prim, info, diag);
  if (ok) {
    ok &= check_primitive_attributes(info, draco != nullptr, diag);
    ok &= check_position_bounds(info, diag);
    ok &= check_indices_accessor(info, diag);
  }
  info.usable = ok;
  return info;
}

bool ArchiveParser::parse_primitive_attributes(const json& prim, PrimitiveInfo& info,
                                               Diagnostics& diag) const {
  JsonFields f(diag);
  const std::string& ptr = info.pointer;
  const json* attrs = f.object(prim, "attributes", ptr, true);
  if (!attrs) return false;
  bool ok = true;
  for (const auto& [semantic, value] : attrs->items()) {
    int64_t a = -1;
    if (!f.integer_value(value, json_pointer(ptr + "/attributes", semantic), 0, INT64_MAX, &a)) {
      ok = false;
    } else if (static_cast<uint64_t>(a) >= p_.accessors.size()) {
      diag.report("TRL_GLTF_INDEX", json_pointer(ptr + "/attributes", semantic),
                  "accessor " + std::to_string(a) + " of " + std::to_string(p_.accessors.size()));
      ok = false;
    } else {
      info.attributes[semantic] = a;
    }
  }
  return ok;
}

bool ArchiveParser::check_primitive_mode(const json& prim, const PrimitiveInfo& info,
                                         Diagnostics& diag) const {
  JsonFields f(diag);
  const std::string& ptr = info.pointer;
  bool ok = true;
  int64_t mode = 4;
  if (f.integer(prim, "mode", ptr, false, 0, 6, &mode) && mode != 4) {
    diag.report("TRL_GLTF_PRIMITIVE", ptr + "/mode",
                "mode " + std::to_string(mode) + "; archives hold TRIANGLES (4)");
    ok = false;
  }
  if (info.indices < 0) {
    diag.report("TRL_GLTF_PRIMITIVE", ptr + "/indices", "archive primitives are indexed");
    ok = false;
  }
  return ok;
}

// KHR_draco_mesh_compression: the payload's bufferView and the Draco ids of the attributes.
bool ArchiveParser::parse_draco_extension(const json* draco, PrimitiveInfo& info,
                                          Diagnostics& diag) const {
  const std::string& ptr = info.pointer;
  if (!draco) {
    diag.report("TRL_DRACO_MISSING", ptr + "/extensions",
                "the primitive has no KHR_draco_mesh_compression payload");
    return false;
  }
  const std::string dptr = ptr + "/extensions/" + kDraco;
  if (!used_.count(kDraco)) {
    diag.report("TRL_EXTENSION_UNDECLARED", dptr,
                std::string(kDraco) + " is not in extensionsUsed");
  }
  if (!draco->is_object()) {
    diag.report("TRL_JSON_TYPE", dptr, "expected an object");
    return false;
  }
  JsonFields f(diag);
  bool ok =
      read_index(f, diag, *draco, "bufferView", dptr, p_.views.size(), true, &info.draco_view);
  const json* ids = f.object(*draco, "attributes", dptr, true);
  if (!ids) return false;
  for (const auto& [semantic, value] : ids->items()) {
    int64_t id = -1;
    if (f.integer_value(value, json_pointer(dptr + "/attributes", semantic), 0, 1 << 30, &id)) {
      info.draco_attributes[semantic] = static_cast<int>(id);
      if (!info.attributes.count(semantic)) {
        diag.report("TRL_DRACO_ATTRIBUTE", json_pointer(dptr + "/attributes", semantic),
                    "'" + semantic + "' is compressed but not an attribute of the primitive");
        ok = false;
      }
    } else {
      ok = false;
    }
  }
  return ok;
}

bool ArchiveParser::check_primitive_attributes(const PrimitiveInfo& info, bool has_draco,
                                               Diagnostics& diag) const {
  const std::string& ptr = info.pointer;
  const std::string atlas = "TEXCOORD_" + std::to_string(info.atlas_texcoord);
  struct Need {
    std::string semantic;
    const char* type;
    bool required;
  };
  const std::vector<Need> needs = {
      {"POSITION", "VEC3", true},    {"NORMAL", "VEC3", true},
      {atlas, "VEC2", true},         {kFrameTangentSemantic, "VEC4", true},
      {"TEXCOORD_0", "VEC2", false}, {"TANGENT", "VEC4", false}};
  bool ok = true;
  uint64_t count = 0;
  for (const Need& n : needs) {
    const auto it = info.attributes.find(n.semantic);
    const std::string aptr = json_pointer(ptr + "/attributes", n.semantic);
    if (it == info.attributes.end()) {
      if (n.required) {
        diag.report("TRL_GLTF_PRIMITIVE", aptr,
                    "the primitive has no " + n.semantic + " attribute");
        ok = false;
      }
      continue;
    }
    const AccessorInfo& acc = p_.accessors[it->second];
    if (!acc.usable) {
      ok = false;
      continue;
    }
    if (acc.type != n.type || acc.component_type != 5126) {
      diag.report("TRL_GLTF_PRIMITIVE", aptr,
                  n.semantic + " must be a float " + n.type + " accessor, not " +
                      std::to_string(acc.component_type) + " " + acc.type);
      ok = false;
    }
    if (count == 0) count = acc.count;
    if (acc.count != count) {
      diag.report("TRL_GLTF_PRIMITIVE", aptr,
                  n.semantic + " has " + std::to_string(acc.count) + " elements, POSITION " +
                      std::to_string(count));
      ok = false;
    }
    if (draco_required_ && acc.buffer_view >= 0) {
      diag.report("TRL_GLTF_PRIMITIVE", aptr,
                  "with KHR_draco_mesh_compression required, attribute accessors must not "
                  "have a bufferView");
      ok = false;
    }
    if (!info.draco_attributes.count(n.semantic) && has_draco) {
      diag.report("TRL_DRACO_ATTRIBUTE", ptr + "/extensions/" + kDraco + "/attributes",
                  "the Draco payload does not hold " + n.semantic);
      ok = false;
    }
  }
  return ok;
}

bool ArchiveParser::check_position_bounds(const PrimitiveInfo& info, Diagnostics& diag) const {
  const auto it = info.attributes.find("POSITION");
  if (it == info.attributes.end()) return true;
  const AccessorInfo& acc = p_.accessors[it->second];
  if (acc.usable && (acc.min.size() != 3 || acc.max.size() != 3)) {
    diag.report("TRL_GLTF_ACCESSOR", json_pointer("/accessors", it->second),
                "a POSITION accessor needs min and max");
    return false;
  }
  return true;
}

bool ArchiveParser::check_indices_accessor(const PrimitiveInfo& info, Diagnostics& diag) const {
  if (info.indices < 0) return true;
  const std::string& ptr = info.pointer;
  const AccessorInfo& acc = p_.accessors[info.indices];
  const uint32_t ct = acc.component_type;
  bool ok = true;
  if (acc.usable &&
      (acc.type != "SCALAR" || (ct != 5121 && ct != 5123 && ct != 5125) || acc.count % 3 != 0)) {
    diag.report("TRL_GLTF_PRIMITIVE", ptr + "/indices",
                "indices must be an unsigned SCALAR accessor with a multiple of 3 elements");
    ok = false;
  }
  if (acc.usable && draco_required_ && acc.buffer_view >= 0) {
    diag.report("TRL_GLTF_PRIMITIVE", ptr + "/indices",
                "with KHR_draco_mesh_compression required, the indices accessor must not "
                "have a bufferView");
    ok = false;
  }
  return ok && acc.usable;
}

void ArchiveParser::parse_nodes(Diagnostics& diag) {
  JsonFields f(diag);
  const size_t mesh_count =
      p_.json.contains("meshes") && p_.json["meshes"].is_array() ? p_.json["meshes"].size() : 0;
  size_t node_count = 0;
  if (const json* nodes = f.array(p_.json, "nodes", "", false, limits::kMaxNodes)) {
    node_count = nodes->size();
    for (size_t i = 0; i < nodes->size(); ++i) {
      const std::string ptr = json_pointer("/nodes", i);
      const json& n = (*nodes)[i];
      if (!n.is_object()) {
        diag.report("TRL_JSON_TYPE", ptr, "expected an object");
        continue;
      }
      int64_t mesh = -1;
      if (f.integer(n, "mesh", ptr, false, 0, INT64_MAX, &mesh) && mesh >= 0 &&
          static_cast<uint64_t>(mesh) >= mesh_count) {
        diag.report("TRL_GLTF_INDEX", ptr + "/mesh",
                    "mesh " + std::to_string(mesh) + " of " + std::to_string(mesh_count));
      }
      if (const json* children = f.array(n, "children", ptr, false, limits::kMaxNodes)) {
        for (size_t c = 0; c < children->size(); ++c) {
          int64_t child = -1;
          if (f.integer_value((*children)[c], json_pointer(ptr + "/children", c), 0, INT64_MAX,
                              &child) &&
              static_cast<uint64_t>(child) >= nodes->size()) {
            diag.report("TRL_GLTF_INDEX", json_pointer(ptr + "/children", c),
                        "node " + std::to_string(child) + " of " + std::to_string(nodes->size()));
          }
        }
      }
      if (mesh >= 0) {
        for (const char* key : {"matrix", "translation", "rotation", "scale"}) {
          if (n.contains(key)) {
            diag.report("TRL_GLTF_NODE_TRANSFORM", ptr + "/" + key,
                        "the node has a transform; archive geometry is in world space, so viewers "
                        "and Trillium would place it differently");
            break;
          }
        }
      }
    }
  }
  size_t scene_count = 0;
  if (const json* scenes = f.array(p_.json, "scenes", "", false, limits::kMaxNodes)) {
    scene_count = scenes->size();
    for (size_t s = 0; s < scenes->size(); ++s) {
      const std::string ptr = json_pointer("/scenes", s);
      if (!(*scenes)[s].is_object()) {
        diag.report("TRL_JSON_TYPE", ptr, "expected an object");
        continue;
      }
      if (const json* ids = f.array((*scenes)[s], "nodes", ptr, false, limits::kMaxNodes)) {
        for (size_t k = 0; k < ids->size(); ++k) {
          int64_t id = -1;
          if (f.integer_value((*ids)[k], json_pointer(ptr + "/nodes", k), 0, INT64_MAX, &id) &&
              static_cast<uint64_t>(id) >= node_count) {
            diag.report("TRL_GLTF_INDEX", json_pointer(ptr + "/nodes", k),
                        "node " + std::to_string(id) + " of " + std::to_string(node_count));
          }
        }
      }
    }
  }
  int64_t scene = -1;
  if (f.integer(p_.json, "scene", "", false, 0, INT64_MAX, &scene) && scene >= 0 &&
      static_cast<uint64_t>(scene) >= scene_count) {
    diag.report("TRL_GLTF_INDEX", "/scene",
                "scene " + std::to_string(scene) + " of " + std::to_string(scene_count));
  }
}

}  // namespace trillium::format::detail
