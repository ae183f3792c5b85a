// Structure checks of an archive: GLB, glTF JSON, extension (version, schema, references, sizes).
#include "format/container/archive_parser.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>
#include <utility>

#include "format/basis/haar_basis.h"
#include "format/basis/icosahedron.h"
#include "format/container/draco_codec.h"
#include "format/container/json_io.h"
#include "format/container/json_schema.h"
#include "format/container/limits.h"

namespace trillium::format::detail {
namespace {

using nlohmann::json;
constexpr const char* kDraco = "KHR_draco_mesh_compression";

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

bool parse_version(const std::string& s, int* major, int* minor) {
  const size_t dot = s.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 >= s.size() || dot > 6 ||
      s.size() - dot > 7) {
    return false;
  }
  auto digits = [](std::string_view d, int* out) {
    if (d.size() > 1 && d[0] == '0') return false;
    int v = 0;
    for (char c : d) {
      if (c < '0' || c > '9') return false;
      v = v * 10 + (c - '0');
    }
    *out = v;
    return true;
  };
  return digits(std::string_view(s).substr(0, dot), major) &&
         digits(std::string_view(s).substr(dot + 1), minor);
}

const json* member(const json& obj, std::string_view key) {
  if (!obj.is_object()) return nullptr;
  const auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

// An integer of the extension's JSON, read through the one checked path (json_io.h): integral and
// within [min, max], which repeats the schema's range and must fit T. The schema has already
// bounded the value, so a failure here is a gap in the schema, reported (TRL_JSON_TYPE) instead of
// converted. An absent optional member leaves *out untouched.
template <class T>
bool read_integer(JsonFields& f, const json& obj, std::string_view key, const std::string& pointer,
                  bool required, int64_t min, int64_t max, T* out) {
  if (!std::in_range<T>(min) || !std::in_range<T>(max)) {
    throw std::logic_error("read_integer: range of '" + std::string(key) + "' exceeds its type");
  }
  int64_t v = 0;
  if (!obj.contains(key)) return f.integer(obj, key, pointer, required, min, max, &v);
  if (!f.integer(obj, key, pointer, required, min, max, &v)) return false;
  *out = static_cast<T>(v);
  return true;
}

// An id (an index into an array of the extension or of the glTF): 0..limits::kMaxId.
bool read_id(JsonFields& f, const json& obj, std::string_view key, const std::string& pointer,
             bool required, int64_t* out) {
  return read_integer(f, obj, key, pointer, required, 0, limits::kMaxId, out);
}

// The extension object `name` of obj["extensions"], if any.
const json* extension_of(const json& obj, std::string_view name) {
  const json* exts = member(obj, "extensions");
  return exts ? member(*exts, name) : nullptr;
}

}  // namespace

ArchiveParser::ArchiveParser(std::shared_ptr<ByteSource> source, std::string name,
                             ReadOptions options)
    : source_(std::move(source)), name_(std::move(name)), options_(options) {}

bool ArchiveParser::parse(Diagnostics& diag) {
  const size_t errors = diag.error_count();
  const auto glb = parse_glb(*source_, diag);
  if (!glb) return false;
  p_.glb = *glb;
  if (glb->json_length > limits::kMaxJsonBytes) {
    diag.report("TRL_JSON_TOO_LARGE", "",
                "JSON chunk of " + std::to_string(glb->json_length) + " bytes; the cap is " +
                    std::to_string(limits::kMaxJsonBytes),
                glb->json_offset);
    return false;
  }
  std::vector<uint8_t> text(static_cast<size_t>(glb->json_length));
  if (!source_->read(glb->json_offset, text)) {
    diag.report("TRL_IO_ERROR", "", "cannot read the JSON chunk", glb->json_offset);
    return false;
  }
  auto j = parse_guarded(text, glb->json_offset, diag);
  if (!j) return false;
  if (!j->is_object()) {
    diag.report("TRL_JSON_INVALID", "", "the glTF JSON must be an object", glb->json_offset);
    return false;
  }
  p_.json = std::move(*j);
  // A newer minor version makes unknown properties expected (info, not warning) everywhere, so
  // the version is looked at before any schema check; parse_extension() reports on it.
  if (const json* ext = extension_of(p_.json, kExtensionName)) {
    if (const json* v = member(*ext, "version"); v && v->is_string()) {
      int major = 0, minor = 0;
      if (parse_version(v->get<std::string>(), &major, &minor) && major == kFormatMajor &&
          minor > kFormatMinor) {
        schema_options_.unknown_property_severity = Severity::kInfo;
      }
    }
  }
  parse_core(diag);
  parse_extension(diag);
  return diag.error_count() == errors;
}

bool ArchiveParser::parse_core(Diagnostics& diag) {
  JsonFields f(diag);
  const json& root = p_.json;
  // asset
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
  // extensionsUsed / extensionsRequired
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

  // buffers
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
  parse_buffer_views(diag);
  parse_accessors(diag);
  parse_materials(diag);
  parse_meshes(diag);
  parse_nodes(diag);
  return true;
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
      const std::string eptr = ptr + "/extensions/" + kExtensionName;
      if (!SchemaSet::embedded().check("bufferView.TRILLIUM_prt_relighting.schema.json", *ext, eptr,
                                       diag, schema_options_)) {
        info.usable = false;
        continue;
      }
      info.has_checksum = parse_checksum_hex(ext->value("checksum", std::string()), &info.checksum);
      parse_compression(ext->value("compression", std::string("none")), &info.compression);
      parse_filter(ext->value("filter", std::string("none")), &info.filter);
      if (!read_integer(f, *ext, "elementSize", eptr, false, 1, 16, &info.element_size)) {
        info.usable = false;
      }
      if (info.compression != Compression::kNone) {
        info.decoded_length = 0;
        if (!read_integer(f, *ext, "decodedByteLength", eptr, true, 0, int64_t{1} << 44,
                          &info.decoded_length)) {
          info.usable = false;
        } else if (info.decoded_length >
                   info.length * limits::kMaxCompressionRatio + limits::kCompressionSlack) {
          diag.report("TRL_COMPRESSION_RATIO", eptr + "/decodedByteLength",
                      "decodedByteLength " + std::to_string(info.decoded_length) + " for " +
                          std::to_string(info.length) + " stored bytes exceeds the cap of " +
                          std::to_string(limits::kMaxCompressionRatio) + "x + 64 KiB");
          info.usable = false;
        }
      }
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
      const std::string eptr = ptr + "/extensions/" + kExtensionName;
      if (!used_.count(kExtensionName)) {
        diag.report("TRL_EXTENSION_UNDECLARED", eptr,
                    std::string(kExtensionName) + " is not in extensionsUsed");
      }
      if (!SchemaSet::embedded().check("material.TRILLIUM_prt_relighting.schema.json", *ext, eptr,
                                       diag, schema_options_)) {
        continue;
      }
      const json& lobes = (*ext)["lobes"];
      for (size_t k = 0; k < lobes.size(); ++k) {
        int64_t id = -1;
        f.integer_value(lobes[k], json_pointer(eptr + "/lobes", k), 0, limits::kMaxId, &id);
        out.lobes.push_back(static_cast<int>(id));
      }
      // The schema bounds each weight to [0, FLT_MAX], so the float32 is finite and >= 0.
      if (const json* w = member(*ext, "lobeWeights")) {
        for (const json& v : *w)
          out.lobe_weights.emplace_back(v[0].get<float>(), v[1].get<float>(), v[2].get<float>());
      }
      read_integer(f, *ext, "weightTexture", eptr, false, 0, limits::kMaxId, &out.weight_texture);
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
      PrimitiveInfo info;
      info.pointer = json_pointer(mptr + "/primitives", k);
      info.name = name;
      const std::string& ptr = info.pointer;
      const json& prim = (*prims)[k];
      bool ok = true;
      if (!prim.is_object()) {
        diag.report("TRL_JSON_TYPE", ptr, "expected an object");
        p_.primitives.push_back(std::move(info));
        continue;
      }
      auto index = [&](const json& obj, const char* key, const std::string& at, size_t size,
                       bool required, int64_t* out) {
        if (!f.integer(obj, key, at, required, 0, INT64_MAX, out)) return false;
        if (*out >= 0 && static_cast<uint64_t>(*out) >= size) {
          diag.report("TRL_GLTF_INDEX", at + "/" + key,
                      std::to_string(*out) + " refers to none of the " + std::to_string(size));
          *out = -1;
          return false;
        }
        return true;
      };
      if (const json* attrs = f.object(prim, "attributes", ptr, true)) {
        for (const auto& [semantic, value] : attrs->items()) {
          int64_t a = -1;
          if (!f.integer_value(value, json_pointer(ptr + "/attributes", semantic), 0, INT64_MAX,
                               &a)) {
            ok = false;
          } else if (static_cast<uint64_t>(a) >= p_.accessors.size()) {
            diag.report(
                "TRL_GLTF_INDEX", json_pointer(ptr + "/attributes", semantic),
                "accessor " + std::to_string(a) + " of " + std::to_string(p_.accessors.size()));
            ok = false;
          } else {
            info.attributes[semantic] = a;
          }
        }
      } else {
        ok = false;
      }
      ok &= index(prim, "indices", ptr, p_.accessors.size(), false, &info.indices);
      ok &= index(prim, "material", ptr, p_.materials.size(), false, &info.material);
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
      // KHR_draco_mesh_compression
      const json* draco = extension_of(prim, kDraco);
      if (!draco) {
        diag.report("TRL_DRACO_MISSING", ptr + "/extensions",
                    "the primitive has no KHR_draco_mesh_compression payload");
        ok = false;
      } else {
        const std::string dptr = ptr + "/extensions/" + kDraco;
        if (!used_.count(kDraco)) {
          diag.report("TRL_EXTENSION_UNDECLARED", dptr,
                      std::string(kDraco) + " is not in extensionsUsed");
        }
        if (!draco->is_object()) {
          diag.report("TRL_JSON_TYPE", dptr, "expected an object");
          ok = false;
        } else {
          ok &= index(*draco, "bufferView", dptr, p_.views.size(), true, &info.draco_view);
          if (const json* ids = f.object(*draco, "attributes", dptr, true)) {
            for (const auto& [semantic, value] : ids->items()) {
              int64_t id = -1;
              if (f.integer_value(value, json_pointer(dptr + "/attributes", semantic), 0, 1 << 30,
                                  &id)) {
                info.draco_attributes[semantic] = static_cast<int>(id);
                if (!info.attributes.count(semantic)) {
                  diag.report(
                      "TRL_DRACO_ATTRIBUTE", json_pointer(dptr + "/attributes", semantic),
                      "'" + semantic + "' is compressed but not an attribute of the primitive");
                  ok = false;
                }
              } else {
                ok = false;
              }
            }
          } else {
            ok = false;
          }
        }
      }
      // TRILLIUM_prt_relighting on the primitive
      const json* ours = extension_of(prim, kExtensionName);
      if (!ours) {
        diag.report(
            "TRL_GLTF_PRIMITIVE", ptr + "/extensions",
            std::string("the primitive has no ") + kExtensionName + " object (atlasTexCoord)");
        ok = false;
      } else {
        const std::string eptr = ptr + "/extensions/" + kExtensionName;
        if (!SchemaSet::embedded().check("mesh.primitive.TRILLIUM_prt_relighting.schema.json",
                                         *ours, eptr, diag, schema_options_)) {
          ok = false;
        } else {
          ok &= read_integer(f, *ours, "atlasTexCoord", eptr, true, 0, 1, &info.atlas_texcoord);
          ok &= read_id(f, *ours, "visibility", eptr, false, &info.visibility);
        }
      }
      // The attributes the archive needs, their formats and counts.
      if (ok) {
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
          if (!info.draco_attributes.count(n.semantic) && draco) {
            diag.report("TRL_DRACO_ATTRIBUTE", ptr + "/extensions/" + kDraco + "/attributes",
                        "the Draco payload does not hold " + n.semantic);
            ok = false;
          }
        }
        if (const auto it = info.attributes.find("POSITION"); it != info.attributes.end()) {
          const AccessorInfo& acc = p_.accessors[it->second];
          if (acc.usable && (acc.min.size() != 3 || acc.max.size() != 3)) {
            diag.report("TRL_GLTF_ACCESSOR", json_pointer("/accessors", it->second),
                        "a POSITION accessor needs min and max");
            ok = false;
          }
        }
        if (info.indices >= 0) {
          const AccessorInfo& acc = p_.accessors[info.indices];
          const uint32_t ct = acc.component_type;
          if (acc.usable && (acc.type != "SCALAR" || (ct != 5121 && ct != 5123 && ct != 5125) ||
                             acc.count % 3 != 0)) {
            diag.report(
                "TRL_GLTF_PRIMITIVE", ptr + "/indices",
                "indices must be an unsigned SCALAR accessor with a multiple of 3 elements");
            ok = false;
          }
          if (acc.usable && draco_required_ && acc.buffer_view >= 0) {
            diag.report("TRL_GLTF_PRIMITIVE", ptr + "/indices",
                        "with KHR_draco_mesh_compression required, the indices accessor must not "
                        "have a bufferView");
            ok = false;
          }
          ok &= acc.usable;
        }
      }
      info.usable = ok;
      p_.primitives.push_back(std::move(info));
    }
  }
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

bool ArchiveParser::parse_extension(Diagnostics& diag) {
  const json* ext = extension_of(p_.json, kExtensionName);
  if (!ext) {
    diag.report("TRL_EXTENSION_MISSING", "/extensions",
                std::string("no ") + kExtensionName + " root extension: not a Trillium archive");
    return false;
  }
  if (!used_.count(kExtensionName)) {
    diag.report("TRL_EXTENSION_UNDECLARED", kExtPointer,
                std::string(kExtensionName) + " is used but not listed in extensionsUsed");
  }
  if (!ext->is_object()) {
    diag.report("TRL_SCHEMA_TYPE", kExtPointer, "expected an object");
    return false;
  }
  // The version decides how to read everything else, so it comes before the schema.
  const json* version = member(*ext, "version");
  const std::string vptr = kExtPointer + "/version";
  if (!version || !version->is_string()) {
    diag.report("TRL_VERSION_INVALID", vptr, "the extension has no version string");
    return false;
  }
  const std::string text = version->get<std::string>();
  if (!parse_version(text, &p_.version_major, &p_.version_minor)) {
    diag.report("TRL_VERSION_INVALID", vptr, "version '" + text + "' is not MAJOR.MINOR");
    return false;
  }
  const std::string ours = std::to_string(kFormatMajor) + "." + std::to_string(kFormatMinor);
  if (p_.version_major != kFormatMajor) {
    diag.report("TRL_VERSION_UNSUPPORTED", vptr,
                "the archive is " + std::string(kExtensionName) + " " + text +
                    "; this reader supports version " + std::to_string(kFormatMajor) + ".x (" +
                    ours + " and older minors)" +
                    (p_.version_major > kFormatMajor ? ": update Trillium to read it" : ""));
    return false;
  }
  if (p_.version_minor > kFormatMinor) {
    diag.report("TRL_VERSION_NEWER_MINOR", vptr,
                "archive version " + text + " is newer than this reader's " + ours +
                    "; properties it does not know are ignored");
  }
  if (!SchemaSet::embedded().check("glTF.TRILLIUM_prt_relighting.schema.json", *ext, kExtPointer,
                                   diag, schema_options_)) {
    return false;
  }
  p_.kind = (*ext)["archive"] == "light" ? ArchiveKind::kLight : ArchiveKind::kObject;
  if (const json* b = member(*ext, "bakeInfo")) p_.bake_info = *b;

  // Basis
  const json& b = (*ext)["basis"];
  const std::string bptr = kExtPointer + "/basis";
  JsonFields f(diag);
  if (!read_integer(f, b, "level", bptr, true, 0, basis::kMaxLevel, &p_.basis.level)) return false;
  p_.basis.orientation = b["orientation"].get<std::string>();
  p_.basis.numbering = b["numbering"].get<std::string>();
  p_.basis.wavelet = b["wavelet"].get<std::string>();
  parse_checksum_hex(b["areaChecksum"].get<std::string>(), &p_.basis.area_checksum);
  bool basis_ok = true;
  const std::pair<const char*, std::pair<const std::string*, const char*>> names[] = {
      {"orientation", {&p_.basis.orientation, basis::kOrientationName}},
      {"numbering", {&p_.basis.numbering, basis::kNumberingName}},
      {"wavelet", {&p_.basis.wavelet, basis::kWaveletName}}};
  for (const auto& [key, v] : names) {
    if (*v.first != v.second) {
      diag.report(
          "TRL_BASIS_UNKNOWN", bptr + "/" + key,
          "basis " + std::string(key) + " '" + *v.first + "'; this build has '" + v.second + "'");
      basis_ok = false;
    }
  }
  if (basis_ok) {
    const BasisId current = BasisId::current(p_.basis.level);
    if (current.area_checksum != p_.basis.area_checksum) {
      diag.report("TRL_BASIS_CHECKSUM", bptr + "/areaChecksum",
                  "areaChecksum " + checksum_hex(p_.basis.area_checksum) +
                      " differs from this build's " + checksum_hex(current.area_checksum) +
                      " at level " + std::to_string(p_.basis.level) + ": the leaf areas disagree");
      basis_ok = false;
    }
  }
  p_.basis_known = basis_ok;

  if (!parse_sets(*ext, diag)) return false;
  cross_check(diag);
  check_budget(diag);
  return true;
}

namespace {

std::string size_text(uint64_t bytes) {
  char buf[64];
  if (bytes >= (uint64_t{1} << 30)) {
    std::snprintf(buf, sizeof buf, " (%.1f GiB)", static_cast<double>(bytes) / (1u << 30));
  } else if (bytes >= (uint64_t{1} << 20)) {
    std::snprintf(buf, sizeof buf, " (%.1f MiB)", static_cast<double>(bytes) / (1u << 20));
  } else {
    buf[0] = 0;
  }
  return std::to_string(bytes) + " bytes" + buf;
}

}  // namespace

void ArchiveParser::check_budget(Diagnostics& diag) {
  const ResourceBudget& budget = options_.budget;
  // Every reference the reader (read_object / read_light) and the validator's data pass decode,
  // each counted once per reference.
  struct Part {
    uint64_t bytes = 0, references = 0;
  };
  std::map<std::string, Part> parts;
  struct Ref {
    int64_t view;
    std::string part, pointer;
  };
  std::vector<Ref> refs;
  for (const PrimitiveInfo& prim : p_.primitives) {
    refs.push_back(
        {prim.draco_view, "geometry", prim.pointer + "/extensions/" + kDraco + "/bufferView"});
  }
  for (const VisibilityInfo& v : p_.visibility) {
    refs.push_back({v.coverage, "coverage", v.pointer + "/coverage"});
  }
  for (const WeightInfo& w : p_.weights) {
    refs.push_back({w.view, "weights", w.pointer + "/bufferView"});
  }
  if (p_.light.has_prefiltered) {
    refs.push_back({p_.light.prefiltered_view, "prefiltered",
                    kExtPointer + "/lighting/prefiltered/bufferView"});
  }
  for (const SetInfo& s : p_.sets) {
    const std::string owner = s.layout.owner == SetOwner::kVisibility      ? "visibility"
                              : s.layout.owner == SetOwner::kLobe          ? "lobes"
                              : s.layout.owner == SetOwner::kRotationTable ? "table"
                                                                           : "unused sets";
    refs.push_back({s.roots, owner, s.pointer + "/roots"});
    refs.push_back({s.root_scales, owner, s.pointer + "/rootScales"});
    refs.push_back({s.scales, owner, s.pointer + "/scales"});
    for (const BandInfo& b : s.bands) {
      refs.push_back({b.offsets, owner, b.pointer + "/offsets"});
      refs.push_back({b.nodes, owner, b.pointer + "/nodes"});
      refs.push_back({b.codes, owner, b.pointer + "/codes"});
    }
  }
  uint64_t decoded = 0, decompressions = 0;
  const Ref* decoded_at = nullptr;  // the references that cross the budgets
  const Ref* decompression_at = nullptr;
  auto part_list = [&] {
    std::string out;
    for (const auto& [name, part] : parts) {
      out += (out.empty() ? "" : ", ") + name + " " + size_text(part.bytes) + " in " +
             std::to_string(part.references) + " reference" + (part.references == 1 ? "" : "s");
    }
    return out;
  };
  for (const Ref& r : refs) {
    if (r.view < 0 || static_cast<uint64_t>(r.view) >= p_.views.size()) continue;
    const BufferViewInfo& v = p_.views[r.view];
    Part& part = parts[r.part];
    part.bytes += v.decoded_length;
    ++part.references;
    decoded += v.decoded_length;
    if (!decoded_at && decoded > budget.decoded_bytes) decoded_at = &r;
    if (v.compression != Compression::kNone && ++decompressions > budget.decompressions &&
        !decompression_at) {
      decompression_at = &r;
    }
  }
  over_budget_ = decoded_at || decompression_at;
  if (decoded_at) {
    diag.report("TRL_LIMIT_DECODED_BYTES", decoded_at->pointer,
                "reading the archive decodes " + size_text(decoded) +
                    " (every bufferView reference counted, a shared view once per reference), "
                    "beyond the budget of " +
                    size_text(budget.decoded_bytes) + "; the budget is crossed at bufferView " +
                    std::to_string(decoded_at->view) + " (" + decoded_at->part +
                    "). By part: " + part_list() +
                    ". Raise it with ReadOptions::budget.decoded_bytes or --max-decoded-bytes");
  }
  if (decompression_at) {
    diag.report("TRL_LIMIT_DECOMPRESSIONS", decompression_at->pointer,
                "reading the archive takes " + std::to_string(decompressions) +
                    " decompressions (references to compressed bufferViews), beyond the budget "
                    "of " +
                    std::to_string(budget.decompressions) + "; crossed at bufferView " +
                    std::to_string(decompression_at->view) + " (" + decompression_at->part +
                    "). Raise it with ReadOptions::budget.decompressions or "
                    "--max-decompressions");
  }
  uint64_t texels = 0;
  for (const VisibilityInfo& v : p_.visibility) {
    const uint64_t before = texels;
    texels += uint64_t{v.width} * v.height;
    if (before <= budget.atlas_texels && texels > budget.atlas_texels) {
      over_budget_ = true;
      diag.report("TRL_LIMIT_ATLAS_TEXELS", v.pointer,
                  "visibility textures of " + std::to_string(texels) + " texels up to this one (" +
                      std::to_string(v.width) + " x " + std::to_string(v.height) +
                      "), beyond the budget of " + std::to_string(budget.atlas_texels) +
                      " (a reader keeps 4 bytes per texel whatever the coverage; raise it with "
                      "ReadOptions::budget.atlas_texels or --max-atlas-texels)");
    }
  }
}

bool ArchiveParser::parse_sets(const json& ext, Diagnostics& diag) {
  const std::string sptr = kExtPointer + "/coefficientSets";
  const json* sets = member(ext, "coefficientSets");
  if (!sets) return true;
  JsonFields f(diag);
  for (size_t i = 0; i < sets->size(); ++i) {
    const json& s = (*sets)[i];
    SetInfo info;
    info.pointer = json_pointer(sptr, i);
    const std::string& ptr = info.pointer;
    bool ok = read_integer(f, s, "level", ptr, true, 0, basis::kMaxLevel, &info.level);
    ok &=
        read_integer(f, s, "itemCount", ptr, true, 0, int64_t{limits::kMaxItems}, &info.item_count);
    info.dense = s["layout"] == "dense";
    parse_encoding(s["encoding"].get<std::string>(), &info.encoding);
    ok &= read_id(f, s, "roots", ptr, false, &info.roots);
    ok &= read_id(f, s, "rootScales", ptr, false, &info.root_scales);
    ok &= read_id(f, s, "scales", ptr, false, &info.scales);
    if (info.level != p_.basis.level) {
      diag.report("TRL_STRUCTURE", ptr + "/level",
                  "level " + std::to_string(info.level) + " differs from the basis level " +
                      std::to_string(p_.basis.level));
      ok = false;
    }
    const json& bands = s["bands"];
    int expect_begin = 0;
    for (size_t k = 0; k < bands.size(); ++k) {
      BandInfo band;
      band.pointer = json_pointer(ptr + "/bands", k);
      const json& bj = bands[k];
      ok &= read_integer(f, bj, "depthBegin", band.pointer, true, 0, basis::kMaxLevel - 1,
                         &band.depth_begin);
      ok &=
          read_integer(f, bj, "depthEnd", band.pointer, true, 1, basis::kMaxLevel, &band.depth_end);
      ok &= read_integer(f, bj, "entryCount", band.pointer, true, 0,
                         int64_t{limits::kMaxBandEntries}, &band.entry_count);
      ok &= read_id(f, bj, "offsets", band.pointer, false, &band.offsets);
      ok &= read_id(f, bj, "nodes", band.pointer, false, &band.nodes);
      ok &= read_id(f, bj, "codes", band.pointer, false, &band.codes);
      if (band.depth_begin != expect_begin || band.depth_end <= band.depth_begin ||
          band.depth_end > info.level) {
        diag.report("TRL_STRUCTURE", band.pointer,
                    "band depths [" + std::to_string(band.depth_begin) + ", " +
                        std::to_string(band.depth_end) + "): bands must partition [0, " +
                        std::to_string(info.level) + ") in order (next expected to begin at " +
                        std::to_string(expect_begin) + ")");
        ok = false;
      }
      expect_begin = band.depth_end;
      info.bands.push_back(std::move(band));
    }
    if (ok && expect_begin != info.level) {
      diag.report("TRL_STRUCTURE", ptr + "/bands",
                  "the bands end at depth " + std::to_string(expect_begin) + ", not at the level " +
                      std::to_string(info.level));
      ok = false;
    }
    info.usable = ok;
    p_.sets.push_back(std::move(info));
  }
  return true;
}

bool ArchiveParser::check_view_ref(int64_t view, uint64_t expected, const std::string& pointer,
                                   const char* what, Diagnostics& diag) const {
  if (view < 0) {
    if (expected == 0) return true;
    diag.report(
        "TRL_STRUCTURE", pointer,
        std::string("no bufferView for ") + what + " (" + std::to_string(expected) + " bytes)");
    return false;
  }
  if (static_cast<uint64_t>(view) >= p_.views.size()) {
    diag.report("TRL_GLTF_INDEX", pointer,
                "bufferView " + std::to_string(view) + " of " + std::to_string(p_.views.size()));
    return false;
  }
  const BufferViewInfo& v = p_.views[view];
  if (!v.has_checksum) {
    diag.report(
        "TRL_CHECKSUM_MISSING", json_pointer("/bufferViews", view),
        std::string("the bufferView holding ") + what + " has no " + kExtensionName + " checksum");
  }
  if (v.offset % 8 != 0) {
    diag.report("TRL_BUFFER_VIEW_UNALIGNED", json_pointer("/bufferViews", view),
                std::string("the bufferView holding ") + what + " starts at file offset " +
                    std::to_string(v.offset) + ", not a multiple of 8");
  }
  if (v.decoded_length != expected) {
    diag.report("TRL_VIEW_SIZE", pointer,
                std::string(what) + ": bufferView " + std::to_string(view) + " decodes to " +
                    std::to_string(v.decoded_length) + " bytes, " + std::to_string(expected) +
                    " expected");
    return false;
  }
  return v.usable;
}

void ArchiveParser::cross_check(Diagnostics& diag) {
  JsonFields f(diag);
  const json& ext = p_.json["extensions"][kExtensionName];
  const bool object = p_.kind == ArchiveKind::kObject;
  std::vector<int> references(p_.sets.size(), 0);
  auto set_ref = [&](int64_t set, const std::string& pointer, SetOwner owner, size_t index) {
    if (set < 0 || static_cast<uint64_t>(set) >= p_.sets.size()) {
      diag.report(
          "TRL_REFERENCE", pointer,
          "coefficient set " + std::to_string(set) + " of " + std::to_string(p_.sets.size()));
      return false;
    }
    if (++references[set] > 1) {
      diag.report("TRL_SET_SHARED", pointer,
                  "coefficient set " + std::to_string(set) + " is already used by another owner");
      return false;
    }
    p_.sets[set].layout.owner = owner;
    p_.sets[set].layout.owner_index = index;
    return true;
  };
  // Sizes of every set's arrays.
  for (SetInfo& s : p_.sets) {
    const uint64_t eb = encoding_bytes(s.encoding);
    const bool scaled = encoding_has_scales(s.encoding);
    bool ok = s.usable;
    ok &= check_view_ref(s.roots, uint64_t{s.item_count} * basis::kRootCount * eb,
                         s.pointer + "/roots", "roots", diag);
    ok &= check_view_ref(s.root_scales, scaled ? uint64_t{s.item_count} * 4 : 0,
                         s.pointer + "/rootScales", "root scales", diag);
    ok &= check_view_ref(s.scales, scaled ? uint64_t{s.item_count} * 4 : 0, s.pointer + "/scales",
                         "scales", diag);
    for (BandInfo& b : s.bands) {
      const uint64_t max_entries = s.item_count * band_node_count(b.depth_begin, b.depth_end);
      if (b.entry_count > max_entries || (s.dense && b.entry_count != max_entries)) {
        diag.report("TRL_COUNT_MISMATCH", b.pointer + "/entryCount",
                    "entryCount " + std::to_string(b.entry_count) +
                        (s.dense ? " must be " : " exceeds ") + std::to_string(max_entries) + " (" +
                        std::to_string(s.item_count) + " items x " +
                        std::to_string(band_node_count(b.depth_begin, b.depth_end)) +
                        " nodes of the band)");
        ok = false;
        continue;
      }
      if (s.dense && (b.offsets >= 0 || b.nodes >= 0)) {
        diag.report("TRL_STRUCTURE", b.pointer, "a dense band has no offsets or nodes");
        ok = false;
      }
      if (!s.dense) {
        ok &= check_view_ref(b.offsets, (uint64_t{s.item_count} + 1) * 4, b.pointer + "/offsets",
                             "band offsets", diag);
        ok &= check_view_ref(b.nodes, b.entry_count * 4, b.pointer + "/nodes", "band nodes", diag);
      }
      ok &=
          check_view_ref(b.codes, b.entry_count * 3 * eb, b.pointer + "/codes", "band codes", diag);
    }
    s.usable = ok;
    s.layout.level = s.level;
    s.layout.item_count = s.item_count;
    s.layout.dense = s.dense;
    s.layout.encoding = s.encoding;
    s.layout.bands.clear();
    for (const BandInfo& b : s.bands) {
      uint64_t stored = 0;
      for (int64_t v : {b.offsets, b.nodes, b.codes}) {
        if (v >= 0 && static_cast<uint64_t>(v) < p_.views.size()) stored += p_.views[v].length;
      }
      s.layout.bands.push_back({b.depth_begin, b.depth_end, b.entry_count, stored});
    }
  }
  for (const PrimitiveInfo& prim : p_.primitives) {
    if (prim.draco_view >= 0 && !p_.views[prim.draco_view].has_checksum) {
      diag.report(
          "TRL_CHECKSUM_MISSING", json_pointer("/bufferViews", prim.draco_view),
          std::string("the Draco payload's bufferView has no ") + kExtensionName + " checksum");
    }
  }
  // Visibility textures
  if (const json* vis = member(ext, "visibility")) {
    for (size_t i = 0; i < vis->size(); ++i) {
      const json& v = (*vis)[i];
      VisibilityInfo info;
      info.pointer = json_pointer(kExtPointer + "/visibility", i);
      read_integer(f, v, "width", info.pointer, true, 1, limits::kMaxTextureSide, &info.width);
      read_integer(f, v, "height", info.pointer, true, 1, limits::kMaxTextureSide, &info.height);
      read_id(f, v, "coverage", info.pointer, true, &info.coverage);
      read_id(f, v, "coefficients", info.pointer, true, &info.set);
      check_view_ref(info.coverage, (uint64_t{info.width} * info.height + 7) / 8,
                     info.pointer + "/coverage", "coverage", diag);
      if (!set_ref(info.set, info.pointer + "/coefficients", SetOwner::kVisibility, i)) {
        info.set = -1;
      } else if (p_.sets[info.set].item_count == 0) {
        diag.report("TRL_STRUCTURE", info.pointer + "/coefficients",
                    "the visibility texture covers no texel (coefficient set " +
                        std::to_string(info.set) + " has no item): nothing could be shaded");
      }
      p_.visibility.push_back(std::move(info));
    }
  }
  // BRDF lobes
  if (const json* lobes = member(ext, "lobes")) {
    for (size_t i = 0; i < lobes->size(); ++i) {
      const json& l = (*lobes)[i];
      LobeInfo info;
      info.pointer = json_pointer(kExtPointer + "/lobes", i);
      info.lobe.kind = l["kind"].get<std::string>();
      info.lobe.roughness = l.value("roughness", 0.0);
      info.lobe.views.kind = l["views"]["kind"].get<std::string>();
      read_integer(f, l["views"], "resolution", info.pointer + "/views", false, 1,
                   limits::kMaxViewResolution, &info.lobe.views.resolution);
      if (const json* albedo = member(l, "albedo")) {
        // The schema asks for 2..1024 numbers >= 0; a float32 must also hold each one.
        const std::string aptr = info.pointer + "/albedo";
        if (info.lobe.views.kind == "constant") {
          diag.report("TRL_DATA_LOBE_ALBEDO", aptr,
                      "a constant lobe has one slice and no view to correct: albedo is for "
                      "view grids");
        }
        for (size_t k = 0; k < albedo->size(); ++k) {
          const double a = (*albedo)[k].get<double>();
          const float a32 = static_cast<float>(a);
          if (!(std::isfinite(a32) && a32 >= 0.0f)) {
            diag.report("TRL_DATA_LOBE_ALBEDO", json_pointer(aptr, k),
                        "albedo " + json(a).dump() + " is not a finite float32 >= 0");
            info.lobe.albedo.clear();
            break;
          }
          info.lobe.albedo.push_back(a32);
        }
      }
      read_id(f, l, "slices", info.pointer, true, &info.set);
      if (!set_ref(info.set, info.pointer + "/slices", SetOwner::kLobe, i)) {
        info.set = -1;
      } else if (p_.sets[info.set].item_count != info.lobe.views.slice_count()) {
        diag.report("TRL_COUNT_MISMATCH", info.pointer + "/slices",
                    "the view grid has " + std::to_string(info.lobe.views.slice_count()) +
                        " slices, coefficient set " + std::to_string(info.set) + " has " +
                        std::to_string(p_.sets[info.set].item_count) + " items");
      }
      p_.lobes.push_back(std::move(info));
    }
  }
  // Weight textures
  if (const json* weights = member(ext, "weightTextures")) {
    for (size_t i = 0; i < weights->size(); ++i) {
      const json& w = (*weights)[i];
      WeightInfo info;
      info.pointer = json_pointer(kExtPointer + "/weightTextures", i);
      read_integer(f, w, "width", info.pointer, true, 1, limits::kMaxTextureSide, &info.width);
      read_integer(f, w, "height", info.pointer, true, 1, limits::kMaxTextureSide, &info.height);
      read_integer(f, w, "lobeCount", info.pointer, true, 1, int64_t{limits::kMaxLobesPerMaterial},
                   &info.lobe_count);
      // The schema allows "atlas" and "material" alone (since 1.3; absent: the atlas).
      if (w.value("coordinates", std::string("atlas")) == "material")
        info.coordinates = WeightCoordinates::kMaterial;
      read_id(f, w, "bufferView", info.pointer, true, &info.view);
      check_view_ref(info.view, uint64_t{info.lobe_count} * info.height * info.width * 4 * 2,
                     info.pointer + "/bufferView", "weights", diag);
      p_.weights.push_back(std::move(info));
    }
  }
  // Lighting
  if (const json* lighting = member(ext, "lighting")) {
    const std::string lptr = kExtPointer + "/lighting";
    LightInfo& L = p_.light;
    L.intensity = lighting->value("intensity", 1.0);
    L.rotation_deg = lighting->value("rotationDegrees", 0.0);
    if (const json* t = member(*lighting, "rotationTable")) {
      L.has_table = true;
      L.table.grid = (*t)["grid"].get<std::string>();
      const json& dims = (*t)["dims"];
      for (size_t k = 0; k < dims.size(); ++k) {
        int64_t d = 0;
        f.integer_value(dims[k], json_pointer(lptr + "/rotationTable/dims", k), 0, 65536, &d);
        L.table.dims.push_back(static_cast<uint32_t>(d));
      }
      read_id(f, *t, "coefficients", lptr + "/rotationTable", true, &L.table_set);
      const std::vector<uint32_t>& d = L.table.dims;
      const bool euler = L.table.grid == "euler-zyz";
      if (euler ? (d.size() == 3 && (d[0] < 1 || d[1] < limits::kMinEulerBetaNodes || d[2] < 1))
                : (d.size() == 2 && (d[0] > limits::kMaxHopfDepth || d[1] < 1))) {
        diag.report("TRL_STRUCTURE", lptr + "/rotationTable/dims",
                    std::string("the rotation grid's dims are outside what a runtime builds: ") +
                        (euler ? "euler-zyz needs [>= 1, >= " +
                                     std::to_string(limits::kMinEulerBetaNodes) + ", >= 1]"
                               : "hopf-icosa needs [0.." + std::to_string(limits::kMaxHopfDepth) +
                                     ", >= 1]"));
      }
      const uint64_t samples = L.table.sample_count();
      if (samples == 0 || samples > limits::kMaxRotationSamples) {
        diag.report("TRL_LIMIT", lptr + "/rotationTable/dims",
                    "the grid has " + std::to_string(samples) + " rotation samples (1.." +
                        std::to_string(limits::kMaxRotationSamples) + " allowed)");
      }
      if (!set_ref(L.table_set, lptr + "/rotationTable/coefficients", SetOwner::kRotationTable,
                   0)) {
        L.table_set = -1;
      } else {
        const SetInfo& s = p_.sets[L.table_set];
        if (!s.dense) {
          diag.report("TRL_STRUCTURE", lptr + "/rotationTable/coefficients",
                      "a rotation table's coefficient set is dense");
        }
        if (s.item_count != 3 * samples) {
          diag.report("TRL_COUNT_MISMATCH", lptr + "/rotationTable/coefficients",
                      std::to_string(samples) + " rotation samples need " +
                          std::to_string(3 * samples) + " items (RGB), the set has " +
                          std::to_string(s.item_count));
        }
      }
    }
    if (const json* e = member(*lighting, "prefiltered")) {
      L.has_prefiltered = true;
      L.prefiltered.mapping = (*e)["mapping"].get<std::string>();
      const std::string eptr = lptr + "/prefiltered";
      read_integer(f, *e, "baseSize", eptr, true, 1, limits::kMaxTextureSide,
                   &L.prefiltered.base_size);
      read_integer(f, *e, "mipCount", eptr, true, 1, limits::kMaxMipCount,
                   &L.prefiltered.mip_count);
      read_id(f, *e, "bufferView", eptr, true, &L.prefiltered_view);
      // The schema asks for a number > 0; a float32 must also hold it (1e39 would be infinite).
      const double scale = e->value("scale", 1.0);
      L.prefiltered.scale = static_cast<float>(scale);
      if (!(std::isfinite(L.prefiltered.scale) && L.prefiltered.scale > 0.0f)) {
        diag.report("TRL_DATA_PREFILTERED_SCALE", lptr + "/prefiltered/scale",
                    "scale " + json(scale).dump() +
                        " is not a finite positive float32 (radiance = texel * scale)");
        L.prefiltered.scale = 1.0f;
      }
      const uint32_t base = L.prefiltered.base_size;
      const uint32_t full = static_cast<uint32_t>(std::floor(std::log2(base))) + 1;
      if (base == 0 || (base & (base - 1)) != 0) {
        diag.report("TRL_STRUCTURE", lptr + "/prefiltered/baseSize",
                    "baseSize " + std::to_string(base) +
                        " is not a power of two (the octahedral mip chain halves it exactly)");
      } else if (L.prefiltered.mip_count > full) {
        diag.report("TRL_STRUCTURE", lptr + "/prefiltered/mipCount",
                    std::to_string(L.prefiltered.mip_count) + " mips for a base of " +
                        std::to_string(L.prefiltered.base_size) + " (at most " +
                        std::to_string(full) + ")");
      } else {
        check_view_ref(L.prefiltered_view, L.prefiltered.texel_value_count() * 2,
                       lptr + "/prefiltered/bufferView", "prefiltered texels", diag);
      }
    }
  }
  // What each kind may hold.
  if (object && member(ext, "lighting")) {
    diag.report("TRL_STRUCTURE", kExtPointer + "/lighting", "an object archive holds no lighting");
  }
  if (!object) {
    for (const char* key : {"visibility", "lobes", "weightTextures"}) {
      if (const json* a = member(ext, key); a && !a->empty()) {
        diag.report("TRL_STRUCTURE", kExtPointer + "/" + key,
                    std::string("a light archive holds no ") + key);
      }
    }
    if (!p_.primitives.empty()) {
      diag.report("TRL_STRUCTURE", "/meshes", "a light archive holds no meshes");
    }
  }
  for (size_t s = 0; s < p_.sets.size(); ++s) {
    if (references[s] == 0) {
      diag.report("TRL_SET_UNUSED", p_.sets[s].pointer,
                  "no visibility texture, lobe or table uses this set");
    }
  }
  // Materials and primitives refer into the extension's arrays.
  for (size_t m = 0; m < p_.materials.size(); ++m) {
    const Material& mat = p_.materials[m].material;
    const std::string eptr = json_pointer("/materials", m) + "/extensions/" + kExtensionName;
    for (size_t k = 0; k < mat.lobes.size(); ++k) {
      if (mat.lobes[k] < 0 || static_cast<size_t>(mat.lobes[k]) >= p_.lobes.size()) {
        diag.report(
            "TRL_REFERENCE", json_pointer(eptr + "/lobes", k),
            "lobe " + std::to_string(mat.lobes[k]) + " of " + std::to_string(p_.lobes.size()));
      }
    }
    uint64_t streams = 0;  // lobe slices blended per pixel
    for (int k : mat.lobes) {
      if (k >= 0 && static_cast<size_t>(k) < p_.lobes.size())
        streams += p_.lobes[k].lobe.views.kind == "constant" ? 1 : 4;
    }
    if (streams > limits::kMaxRhoStreams) {
      diag.report("TRL_LIMIT", eptr + "/lobes",
                  "the material blends " + std::to_string(streams) +
                      " lobe slices per pixel (1 per constant lobe, 4 per view-grid lobe); the "
                      "cap is " +
                      std::to_string(limits::kMaxRhoStreams));
    }
    if (mat.weight_texture >= 0) {
      if (static_cast<size_t>(mat.weight_texture) >= p_.weights.size()) {
        diag.report("TRL_REFERENCE", eptr + "/weightTexture",
                    "weight texture " + std::to_string(mat.weight_texture) + " of " +
                        std::to_string(p_.weights.size()));
      } else if (p_.weights[mat.weight_texture].lobe_count != mat.lobes.size()) {
        diag.report("TRL_COUNT_MISMATCH", eptr + "/weightTexture",
                    "the weight texture weighs " +
                        std::to_string(p_.weights[mat.weight_texture].lobe_count) +
                        " lobes, the material has " + std::to_string(mat.lobes.size()));
      }
      if (!mat.lobe_weights.empty() && mat.lobe_weights.size() != mat.lobes.size()) {
        diag.report("TRL_COUNT_MISMATCH", eptr + "/lobeWeights",
                    std::to_string(mat.lobe_weights.size()) + " weights for " +
                        std::to_string(mat.lobes.size()) + " lobes");
      }
    } else if (mat.lobe_weights.size() != mat.lobes.size()) {
      diag.report("TRL_COUNT_MISMATCH", eptr + "/lobeWeights",
                  std::to_string(mat.lobe_weights.size()) + " weights for " +
                      std::to_string(mat.lobes.size()) + " lobes");
    }
  }
  for (PrimitiveInfo& prim : p_.primitives) {
    const std::string eptr = prim.pointer + "/extensions/" + kExtensionName + "/visibility";
    if (prim.visibility >= 0 && static_cast<size_t>(prim.visibility) >= p_.visibility.size()) {
      diag.report("TRL_REFERENCE", eptr,
                  "visibility texture " + std::to_string(prim.visibility) + " of " +
                      std::to_string(p_.visibility.size()));
      prim.usable = false;
      continue;
    }
    if (prim.visibility >= 0 && prim.material >= 0) {
      const Material& mat = p_.materials[prim.material].material;
      const VisibilityInfo& v = p_.visibility[prim.visibility];
      if (mat.weight_texture >= 0 && static_cast<size_t>(mat.weight_texture) < p_.weights.size()) {
        const WeightInfo& w = p_.weights[mat.weight_texture];
        if (w.coordinates == WeightCoordinates::kMaterial) {
          // Read at the material's texcoords, which must exist apart from the atlas's.
          if (!prim.attributes.count("TEXCOORD_0") || prim.atlas_texcoord == 0) {
            diag.report("TRL_REFERENCE", eptr,
                        "the material's weight texture lies over the material's texture "
                        "coordinates (TEXCOORD_0), which the primitive does not have");
          }
        } else if (w.width != v.width || w.height != v.height) {
          diag.report("TRL_COUNT_MISMATCH", eptr,
                      "the material's weight texture is " + std::to_string(w.width) + "x" +
                          std::to_string(w.height) + ", the visibility texture " +
                          std::to_string(v.width) + "x" + std::to_string(v.height));
        }
      }
    }
  }
}

std::vector<int64_t> referenced_views(const ParsedArchive& p) {
  std::vector<int64_t> out;
  for (const PrimitiveInfo& prim : p.primitives) out.push_back(prim.draco_view);
  for (const SetInfo& s : p.sets) {
    out.insert(out.end(), {s.roots, s.root_scales, s.scales});
    for (const BandInfo& b : s.bands) out.insert(out.end(), {b.offsets, b.nodes, b.codes});
  }
  for (const VisibilityInfo& v : p.visibility) out.push_back(v.coverage);
  for (const WeightInfo& w : p.weights) out.push_back(w.view);
  out.push_back(p.light.prefiltered_view);
  out.erase(std::remove(out.begin(), out.end(), int64_t{-1}), out.end());
  return out;
}

}  // namespace trillium::format::detail
