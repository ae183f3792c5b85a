// Serialises archives: the data model's arrays become bufferViews in coarse-to-fine order,
// described by the glTF JSON and the TRILLIUM_prt_relighting extension. The writer checks
// nothing the reader checks: it writes faithfully what it is given and then reads its own output
// back (WriteOptions::verify) through the one implementation of the format's rules.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <glm/common.hpp>

#include "format/container/archive_io.h"
#include "format/container/archive_parser.h"
#include "format/container/buffer_codec.h"
#include "format/container/draco_codec.h"
#include "format/container/glb.h"
#include "format/container/limits.h"
#include "format/io/atomic_file.h"

#ifndef TRILLIUM_VERSION
#define TRILLIUM_VERSION "0"
#endif

namespace trillium::format {
namespace {

using nlohmann::json;

template <class T>
std::span<const uint8_t> as_bytes(const std::vector<T>& v) {
  return {reinterpret_cast<const uint8_t*>(v.data()), v.size() * sizeof(T)};
}

// One bufferView: its decoded bytes (borrowed from the archive, which outlives the writer) and
// the stored form chosen for it.
struct View {
  std::span<const uint8_t> decoded;
  std::vector<uint8_t> owned;  // compressed bytes, or bytes that had no home in the archive
  std::span<const uint8_t> stored;
  Compression compression = Compression::kNone;
  Filter filter = Filter::kNone;
  size_t element_size = 1;
  uint64_t offset = 0;
  std::string part;
};

class BinBuilder {
 public:
  explicit BinBuilder(const WriteOptions& options) : options_(options) {}

  // Returns the bufferView index, or -1 for empty data (such data has no bufferView).
  int64_t add(std::span<const uint8_t> decoded, size_t element_size, const std::string& part,
              bool compressible = true) {
    if (decoded.empty()) return -1;
    View v;
    v.decoded = decoded;
    v.stored = decoded;
    v.part = part;
    if (compressible && options_.lossless && decoded.size() >= 64) choose_stored(v, element_size);
    v.offset = length_;
    length_ = (length_ + v.stored.size() + 7) / 8 * 8;
    views_.push_back(std::move(v));
    return static_cast<int64_t>(views_.size()) - 1;
  }
  int64_t add_owned(std::vector<uint8_t> bytes, const std::string& part, bool compressible) {
    owned_.push_back(std::make_unique<std::vector<uint8_t>>(std::move(bytes)));
    return add(*owned_.back(), 1, part, compressible);
  }

  const std::vector<View>& views() const { return views_; }
  uint64_t length() const { return length_; }

  json buffer_views_json() const {
    json out = json::array();
    for (const View& v : views_) {
      json ext = {{"checksum", checksum_hex(checksum_xxh3(v.stored))}};
      if (v.compression != Compression::kNone) {
        ext["compression"] = compression_name(v.compression);
        ext["decodedByteLength"] = v.decoded.size();
      }
      if (v.filter != Filter::kNone) {
        ext["filter"] = filter_name(v.filter);
        ext["elementSize"] = v.element_size;
      }
      out.push_back({{"buffer", 0},
                     {"byteOffset", v.offset},
                     {"byteLength", v.stored.size()},
                     {"extensions", {{kExtensionName, ext}}}});
    }
    return out;
  }

 private:
  void choose_stored(View& v, size_t element_size) {
    std::vector<uint8_t> best = zstd_compress(v.decoded, options_.zstd_level);
    Filter filter = Filter::kNone;
    if (element_size > 1 && v.decoded.size() >= 2 * element_size) {
      std::vector<uint8_t> shuffled(v.decoded.size());
      byte_shuffle(v.decoded, element_size, shuffled);
      std::vector<uint8_t> c = zstd_compress(shuffled, options_.zstd_level);
      if (c.size() < best.size()) {
        best = std::move(c);
        filter = Filter::kByteShuffle;
      }
    }
    const double saved = 1.0 - double(best.size()) / double(v.decoded.size());
    const bool within_ratio =
        v.decoded.size() <= best.size() * limits::kMaxCompressionRatio + limits::kCompressionSlack;
    if (saved < options_.min_saving || !within_ratio) return;
    v.owned = std::move(best);
    v.stored = v.owned;
    v.compression = Compression::kZstd;
    v.filter = filter;
    v.element_size = filter == Filter::kByteShuffle ? element_size : 1;
  }

  const WriteOptions& options_;
  std::vector<View> views_;
  std::vector<std::unique_ptr<std::vector<uint8_t>>> owned_;
  uint64_t length_ = 0;
};

// Output of the serialiser: a file or memory.
class Sink {
 public:
  virtual ~Sink() = default;
  virtual void write(std::span<const uint8_t> bytes) = 0;
};
class VectorSink final : public Sink {
 public:
  explicit VectorSink(std::vector<uint8_t>& out) : out_(out) {}
  void write(std::span<const uint8_t> b) override { out_.insert(out_.end(), b.begin(), b.end()); }

 private:
  std::vector<uint8_t>& out_;
};
class FileSink final : public Sink {
 public:
  explicit FileSink(AtomicFile& f) : f_(f) {}
  void write(std::span<const uint8_t> b) override { f_.write(b); }

 private:
  AtomicFile& f_;
};

json basis_json(const BasisId& b) {
  return {{"level", b.level},
          {"orientation", b.orientation},
          {"numbering", b.numbering},
          {"wavelet", b.wavelet},
          {"areaChecksum", checksum_hex(b.area_checksum)}};
}

json vec_json(const float* v, int n) {
  json a = json::array();
  for (int i = 0; i < n; ++i) a.push_back(v[i]);
  return a;
}

struct SetEntry {
  const CoefficientSet* set;
  std::string owner;  // part prefix: "visibility", "lobes", "table"
};

// Serialises the coefficient sets (heads first, then band by band) and returns their JSON.
json add_sets(const std::vector<SetEntry>& sets, BinBuilder& bin) {
  json out = json::array();
  for (const SetEntry& e : sets) {
    const CoefficientSet& s = *e.set;
    json j = {{"level", s.level},
              {"itemCount", s.item_count},
              {"layout", s.dense ? "dense" : "sparse"},
              {"encoding", encoding_name(s.encoding)},
              {"bands", json::array()}};
    const size_t eb = encoding_bytes(s.encoding);
    const int64_t roots = bin.add(s.roots, eb, e.owner + "/roots");
    if (roots >= 0) j["roots"] = roots;
    const int64_t rs = bin.add(as_bytes(s.root_scales), 4, e.owner + "/scales");
    if (rs >= 0) j["rootScales"] = rs;
    const int64_t ds = bin.add(as_bytes(s.scales), 4, e.owner + "/scales");
    if (ds >= 0) j["scales"] = ds;
    out.push_back(std::move(j));
  }
  size_t max_bands = 0;
  for (const SetEntry& e : sets) max_bands = std::max(max_bands, e.set->bands.size());
  for (size_t b = 0; b < max_bands; ++b) {
    for (size_t i = 0; i < sets.size(); ++i) {
      const CoefficientSet& s = *sets[i].set;
      if (b >= s.bands.size()) continue;
      const CoefficientBand& band = s.bands[b];
      const std::string part = sets[i].owner + "/band" + std::to_string(b);
      json j = {{"depthBegin", band.depth_begin},
                {"depthEnd", band.depth_end},
                {"entryCount", band.entry_count(s.item_count, s.level)}};
      const int64_t offsets = bin.add(as_bytes(band.offsets), 4, part + "/offsets");
      if (offsets >= 0) j["offsets"] = offsets;
      const int64_t nodes = bin.add(as_bytes(band.nodes), 4, part + "/nodes");
      if (nodes >= 0) j["nodes"] = nodes;
      const int64_t codes = bin.add(band.codes, encoding_bytes(s.encoding), part + "/codes");
      if (codes >= 0) j["codes"] = codes;
      out[i]["bands"].push_back(std::move(j));
    }
  }
  return out;
}

json gltf_root(const std::string& kind) {
  return {{"asset",
           {{"version", "2.0"},
            {"generator", std::string("Trillium " TRILLIUM_VERSION " (") + kExtensionName + " " +
                              std::to_string(kFormatMajor) + "." + std::to_string(kFormatMinor) +
                              ", " + kind + ")"}}}};
}

// Exact equality of a decoded payload with a primitive's arrays.
bool same_geometry(const Primitive& a, const Primitive& b) {
  return a.positions == b.positions && a.normals == b.normals && a.atlas_uv == b.atlas_uv &&
         a.frame_tangent == b.frame_tangent && a.uv0 == b.uv0 && a.tangents == b.tangents &&
         a.indices == b.indices;
}

uint64_t raw_geometry_bytes(const Primitive& p) {
  return p.positions.size() * 12 + p.normals.size() * 12 + p.atlas_uv.size() * 8 +
         p.frame_tangent.size() * 16 + p.uv0.size() * 8 + p.tangents.size() * 16 +
         p.indices.size() * 4;
}

struct Document {
  json gltf;
  BinBuilder bin;
  std::vector<std::pair<std::string, uint64_t>> raw_overrides;  // part -> raw bytes
  explicit Document(const WriteOptions& o) : bin(o) {}
};

void build_object(const ObjectArchive& a, const WriteOptions& o, Document& doc) {
  json& g = doc.gltf;
  g = gltf_root("object");
  g["extensionsUsed"] = {"KHR_draco_mesh_compression", kExtensionName};
  g["extensionsRequired"] = {"KHR_draco_mesh_compression"};
  json accessors = json::array(), meshes = json::array(), nodes = json::array();
  uint64_t raw_geometry = 0;
  for (size_t i = 0; i < a.primitives.size(); ++i) {
    const Primitive& prim = a.primitives[i];
    const std::string atlas = atlas_semantic(prim);
    DracoPayload payload;
    Primitive decoded;
    std::string reason;
    bool reuse = false;
    if (!prim.draco.empty()) {
      // A payload read from a file: keep it if it still is this geometry.
      std::map<std::string, int> ids = {{"POSITION", 0}, {"NORMAL", 1}};
      int next = 2;
      if (!prim.uv0.empty()) ids["TEXCOORD_0"] = next++;
      ids[atlas] = next++;
      if (!prim.tangents.empty()) ids["TANGENT"] = next++;
      ids[kFrameTangentSemantic] = next++;
      reuse = decode_draco(prim.draco, ids, atlas, &decoded, &reason, limits::kMaxVertices,
                           limits::kMaxTriangles) &&
              same_geometry(decoded, prim);
      if (reuse) payload = {prim.draco, ids};
    }
    if (!reuse) {
      payload = encode_draco(prim, o.draco);
      if (!decode_draco(payload.bytes, payload.attributes, atlas, &decoded, &reason,
                        limits::kMaxVertices, limits::kMaxTriangles)) {
        throw std::runtime_error("Draco cannot decode its own payload for primitive '" + prim.name +
                                 "': " + reason);
      }
    }
    raw_geometry += raw_geometry_bytes(decoded);
    const int64_t view = doc.bin.add_owned(std::move(payload.bytes), "geometry", false);
    json attributes = json::object();
    auto accessor = [&](const char* type, uint64_t count, uint32_t component) {
      accessors.push_back({{"componentType", component}, {"count", count}, {"type", type}});
      return accessors.size() - 1;
    };
    const uint64_t n = decoded.positions.size();
    const size_t pos = accessor("VEC3", n, 5126);
    glm::vec3 lo = decoded.positions[0], hi = decoded.positions[0];
    for (const glm::vec3& v : decoded.positions) {
      lo = glm::min(lo, v);
      hi = glm::max(hi, v);
    }
    accessors[pos]["min"] = vec_json(&lo[0], 3);
    accessors[pos]["max"] = vec_json(&hi[0], 3);
    attributes["POSITION"] = pos;
    attributes["NORMAL"] = accessor("VEC3", n, 5126);
    if (!decoded.uv0.empty()) attributes["TEXCOORD_0"] = accessor("VEC2", n, 5126);
    attributes[atlas] = accessor("VEC2", n, 5126);
    if (!decoded.tangents.empty()) attributes["TANGENT"] = accessor("VEC4", n, 5126);
    attributes[kFrameTangentSemantic] = accessor("VEC4", n, 5126);
    const size_t indices = accessor("SCALAR", decoded.indices.size(), n <= 65535 ? 5123 : 5125);
    json ours = {{"atlasTexCoord", atlas == "TEXCOORD_0" ? 0 : 1}};
    if (prim.visibility >= 0) ours["visibility"] = prim.visibility;
    json primitive = {{"attributes", attributes},
                      {"indices", indices},
                      {"mode", 4},
                      {"extensions",
                       {{"KHR_draco_mesh_compression",
                         {{"bufferView", view}, {"attributes", payload.attributes}}},
                        {kExtensionName, ours}}}};
    if (prim.material >= 0) primitive["material"] = prim.material;
    json mesh = {{"primitives", json::array({primitive})}};
    json node = {{"mesh", i}};
    if (!prim.name.empty()) {
      mesh["name"] = prim.name;
      node["name"] = prim.name;
    }
    meshes.push_back(std::move(mesh));
    nodes.push_back(std::move(node));
  }
  doc.raw_overrides.emplace_back("geometry", raw_geometry);

  json ext = {{"version", std::to_string(a.version_major) + "." + std::to_string(a.version_minor)},
              {"archive", "object"},
              {"basis", basis_json(a.basis)},
              {"bakeInfo", a.bake_info}};
  json visibility = json::array();
  for (const VisibilityTexture& v : a.visibility) {
    json j = {{"width", v.width}, {"height", v.height}};
    const int64_t cov = doc.bin.add(v.coverage, 1, "coverage");
    if (cov >= 0) j["coverage"] = cov;
    visibility.push_back(std::move(j));
  }
  json weights = json::array();
  for (const WeightTexture& w : a.weights) {
    json j = {{"width", w.width}, {"height", w.height}, {"lobeCount", w.lobe_count}};
    // Omitted for the atlas (the default), so that such archives keep their 1.2 bytes.
    if (w.coordinates == WeightCoordinates::kMaterial) j["coordinates"] = "material";
    const int64_t view = doc.bin.add(as_bytes(w.texels), 2, "weights");
    if (view >= 0) j["bufferView"] = view;
    weights.push_back(std::move(j));
  }
  std::vector<SetEntry> sets;
  for (size_t i = 0; i < a.visibility.size(); ++i) {
    visibility[i]["coefficients"] = sets.size();
    sets.push_back({&a.visibility[i].coefficients, "visibility"});
  }
  json lobes = json::array();
  for (const BrdfLobe& l : a.lobes) {
    json views = {{"kind", l.views.kind}};
    if (l.views.resolution != 1 || l.views.kind != "constant")
      views["resolution"] = l.views.resolution;
    json lj = {
        {"kind", l.kind}, {"roughness", l.roughness}, {"views", views}, {"slices", sets.size()}};
    if (!l.albedo.empty())
      lj["albedo"] = vec_json(l.albedo.data(), static_cast<int>(l.albedo.size()));
    lobes.push_back(std::move(lj));
    sets.push_back({&l.slices, "lobes"});
  }
  ext["coefficientSets"] = add_sets(sets, doc.bin);
  ext["visibility"] = visibility;
  ext["lobes"] = lobes;
  ext["weightTextures"] = weights;

  json materials = json::array();
  for (const Material& m : a.materials) {
    const float base[4] = {m.base_color.r, m.base_color.g, m.base_color.b, 1.0f};
    json mj = {{"pbrMetallicRoughness",
                {{"baseColorFactor", vec_json(base, 4)},
                 {"metallicFactor", m.metallic},
                 {"roughnessFactor", m.roughness}}}};
    if (!m.name.empty()) mj["name"] = m.name;
    json ours = {{"lobes", m.lobes}};
    if (!m.lobe_weights.empty()) {
      json w = json::array();
      for (const glm::vec3& v : m.lobe_weights) w.push_back(vec_json(&v[0], 3));
      ours["lobeWeights"] = w;
    }
    if (m.weight_texture >= 0) ours["weightTexture"] = m.weight_texture;
    mj["extensions"] = {{kExtensionName, ours}};
    materials.push_back(std::move(mj));
  }
  if (!materials.empty()) g["materials"] = materials;
  if (!meshes.empty()) {
    g["meshes"] = meshes;
    g["nodes"] = nodes;
    g["accessors"] = accessors;
  }
  json scene = json::object();
  if (!nodes.empty()) {
    json ids = json::array();
    for (size_t i = 0; i < nodes.size(); ++i) ids.push_back(i);
    scene["nodes"] = ids;
  }
  g["scenes"] = json::array({scene});
  g["scene"] = 0;
  g["extensions"] = {{kExtensionName, ext}};
}

void build_light(const LightArchive& a, Document& doc) {
  json& g = doc.gltf;
  g = gltf_root("light");
  g["extensionsUsed"] = {kExtensionName};
  json ext = {{"version", std::to_string(a.version_major) + "." + std::to_string(a.version_minor)},
              {"archive", "light"},
              {"basis", basis_json(a.basis)},
              {"bakeInfo", a.bake_info}};
  // The schema bounds the default rotation to [-360, 360]: the angle modulo a turn.
  json lighting = {{"intensity", a.intensity},
                   {"rotationDegrees", std::fmod(a.rotation_deg, 360.0)}};
  if (a.prefiltered) {
    json j = {{"mapping", a.prefiltered->mapping},
              {"baseSize", a.prefiltered->base_size},
              {"mipCount", a.prefiltered->mip_count}};
    // Written only when it is not 1, so an archive that needs no scale stays what 1.0 wrote.
    if (a.prefiltered->scale != 1.0f) j["scale"] = a.prefiltered->scale;
    const int64_t view = doc.bin.add(as_bytes(a.prefiltered->texels), 2, "prefiltered");
    if (view >= 0) j["bufferView"] = view;
    lighting["prefiltered"] = j;
  }
  std::vector<SetEntry> sets;
  if (a.table) {
    lighting["rotationTable"] = {
        {"grid", a.table->grid}, {"dims", a.table->dims}, {"coefficients", 0}};
    sets.push_back({&a.table->coefficients, "table"});
  }
  ext["coefficientSets"] = add_sets(sets, doc.bin);
  ext["lighting"] = lighting;
  g["scenes"] = json::array({json::object()});
  g["scene"] = 0;
  g["extensions"] = {{kExtensionName, ext}};
}

// Writes the GLB; returns the stats.
ArchiveStats emit(Document& doc, Sink& sink) {
  json& g = doc.gltf;
  const uint64_t bin_length = doc.bin.length();
  if (bin_length > 0) {
    g["buffers"] = json::array({{{"byteLength", bin_length}}});
    g["bufferViews"] = doc.bin.buffer_views_json();
  }
  std::string text = g.dump();
  const uint64_t padded = padded_json_length(text.size());
  const uint64_t total = kGlbHeaderBytes + kChunkHeaderBytes + padded +
                         (bin_length ? kChunkHeaderBytes + bin_length : 0);
  if (total > limits::kMaxFileBytes) {
    throw std::invalid_argument("the archive would have " + std::to_string(total) +
                                " bytes; GLB files are limited to 4 GiB");
  }
  text.resize(padded, ' ');
  sink.write(glb_prefix(padded, bin_length));
  sink.write({reinterpret_cast<const uint8_t*>(text.data()), text.size()});
  ArchiveStats stats;
  stats.file_bytes = total;
  stats.parts.push_back({"json", text.size(), text.size(), 0});
  if (bin_length) {
    sink.write(chunk_header(bin_length, kChunkBin));
    static const uint8_t zeros[8] = {};
    uint64_t at = 0;
    for (const View& v : doc.bin.views()) {
      sink.write(v.stored);
      at = v.offset + v.stored.size();
      const uint64_t next = (at + 7) / 8 * 8;
      if (next > at) sink.write({zeros, static_cast<size_t>(next - at)});
      auto it = std::find_if(stats.parts.begin(), stats.parts.end(),
                             [&](const PartSize& p) { return p.part == v.part; });
      if (it == stats.parts.end()) {
        stats.parts.push_back({v.part, 0, 0, 0});
        it = stats.parts.end() - 1;
      }
      it->raw_bytes += v.decoded.size();
      it->stored_bytes += v.stored.size();
      ++it->views;
    }
  }
  for (const auto& [part, raw] : doc.raw_overrides) {
    for (PartSize& p : stats.parts) {
      if (p.part == part) p.raw_bytes = raw;
    }
  }
  return stats;
}

void verify(std::shared_ptr<ByteSource> source, const std::string& name, ArchiveKind kind) {
  try {
    detail::ArchiveParser parser(std::move(source), name, {});
    Diagnostics diag(name, Diagnostics::Mode::kThrow);
    parser.parse(diag);
    if (parser.parsed().kind != kind) throw std::logic_error("archive kind changed in writing");
    parser.check_all_data(diag);
  } catch (const ArchiveError& e) {
    throw std::invalid_argument(std::string("refusing to write an invalid archive: ") + e.what());
  }
}

template <class Archive, class Build>
ArchiveStats write_file(const std::filesystem::path& path, const Archive& a, const WriteOptions& o,
                        ArchiveKind kind, Build build) {
  Document doc(o);
  build(a, o, doc);
  AtomicFile file(path);
  FileSink sink(file);
  ArchiveStats stats = emit(doc, sink);
  if (o.verify) {
    // Read back what the file holds, through the file system, before it replaces anything.
    verify(open_file_source(file.temp_path()), path.string(), kind);
  }
  file.commit();
  return stats;
}

template <class Archive, class Build>
std::vector<uint8_t> write_bytes(const Archive& a, const WriteOptions& o, ArchiveStats* stats,
                                 ArchiveKind kind, Build build) {
  Document doc(o);
  build(a, o, doc);
  std::vector<uint8_t> out;
  VectorSink sink(out);
  ArchiveStats s = emit(doc, sink);
  if (o.verify) verify(borrowed_source(out), "<memory>", kind);
  if (stats) *stats = std::move(s);
  return out;
}

}  // namespace

ArchiveStats write_object_archive(const std::filesystem::path& path, const ObjectArchive& a,
                                  const WriteOptions& o) {
  return write_file(path, a, o, ArchiveKind::kObject, build_object);
}

ArchiveStats write_light_archive(const std::filesystem::path& path, const LightArchive& a,
                                 const WriteOptions& o) {
  return write_file(
      path, a, o, ArchiveKind::kLight,
      [](const LightArchive& l, const WriteOptions&, Document& d) { build_light(l, d); });
}

std::vector<uint8_t> object_archive_bytes(const ObjectArchive& a, const WriteOptions& o,
                                          ArchiveStats* stats) {
  return write_bytes(a, o, stats, ArchiveKind::kObject, build_object);
}

std::vector<uint8_t> light_archive_bytes(const LightArchive& a, const WriteOptions& o,
                                         ArchiveStats* stats) {
  return write_bytes(
      a, o, stats, ArchiveKind::kLight,
      [](const LightArchive& l, const WriteOptions&, Document& d) { build_light(l, d); });
}

}  // namespace trillium::format
