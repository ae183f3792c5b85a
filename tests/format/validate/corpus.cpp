#include "tests/format/validate/corpus.h"

#include <cmath>
#include <cstring>
#include <functional>

#include <zstd.h>

#include "format/container/archive_io.h"
#include "format/container/buffer_codec.h"
#include "format/container/glb.h"
#include "format/container/limits.h"
#include "tests/format/container/synthetic_archive.h"
#include "tests/support/run_command.h"

namespace trillium::testing {
namespace {

using format::Severity;
using nlohmann::json;
const std::string kExt = format::kExtensionName;

void put32(std::vector<uint8_t>& b, size_t at, uint32_t v) {
  std::memcpy(&b[at], &v, 4);
}
uint32_t get32(const std::vector<uint8_t>& b, size_t at) {
  uint32_t v;
  std::memcpy(&v, &b[at], 4);
  return v;
}

// Edits the decoded (= stored: the archive is written without the lossless stage) bytes of a
// bufferView and re-signs it, so the damage gets past the checksum to the data checks.
std::vector<uint8_t> patch_view(std::vector<uint8_t> glb, size_t view,
                                const std::function<void(uint8_t*, size_t)>& change) {
  json j = glb_json(glb);
  const size_t at = view_file_offset(glb, view);
  const size_t length = j["bufferViews"][view]["byteLength"].get<size_t>();
  change(&glb[at], length);
  j["bufferViews"][view]["extensions"][kExt]["checksum"] =
      format::checksum_hex(format::checksum_xxh3({&glb[at], length}));
  return with_json(glb, j);
}

// One Zstandard frame of `in` whose header does not declare the content size.
std::vector<uint8_t> zstd_frame_without_size(const std::vector<uint8_t>& in) {
  ZSTD_CCtx* ctx = ZSTD_createCCtx();
  ZSTD_CCtx_setParameter(ctx, ZSTD_c_contentSizeFlag, 0);
  ZSTD_CCtx_setParameter(ctx, ZSTD_c_checksumFlag, 1);
  std::vector<uint8_t> out(ZSTD_compressBound(in.size()) + 64);
  ZSTD_outBuffer output{out.data(), out.size(), 0};
  ZSTD_inBuffer input{in.data(), in.size(), 0};
  // Streaming without a pledged size leaves the content size out of the frame header.
  while (ZSTD_compressStream2(ctx, &output, &input, ZSTD_e_end) != 0) {
  }
  ZSTD_freeCCtx(ctx);
  out.resize(output.pos);
  return out;
}

size_t set_view(const json& j, size_t set, const char* key) {
  return j["extensions"][kExt]["coefficientSets"][set][key].get<size_t>();
}
size_t band_view(const json& j, size_t set, size_t band, const char* key) {
  return j["extensions"][kExt]["coefficientSets"][set]["bands"][band][key].get<size_t>();
}

}  // namespace

std::string budget_flags(const Variant& v, bool runtime) {
  if (!v.budget) return "";
  const format::ResourceBudget& b = *v.budget;
  std::string f = " --max-decoded-bytes " + std::to_string(b.decoded_bytes) +
                  " --max-decompressions " + std::to_string(b.decompressions) +
                  " --max-atlas-texels " + std::to_string(b.atlas_texels);
  if (runtime) {
    f += " --max-host-bytes " + std::to_string(b.host_bytes) + " --max-gpu-bytes " +
         std::to_string(b.gpu_bytes);
  }
  return f;
}

LimitedRun run_limited(const std::string& command, uint64_t address_space, int seconds) {
  const std::string cmd = "/bin/sh -c 'ulimit -v " + std::to_string(address_space / 1024) +
                          " && exec timeout -s KILL " + std::to_string(seconds) + " " + command +
                          "'";
  CommandResult c = run_command(cmd, Stderr::kMerge);
  LimitedRun r;
  r.status = c.status;
  r.out = std::move(c.out);
  return r;
}

std::vector<Variant> truncations(size_t count) {
  const std::vector<uint8_t> valid = format::object_archive_bytes(synthetic_object());
  std::vector<Variant> out;
  for (size_t k = 0; k < count; ++k) {
    const size_t cut = k * (valid.size() - 1) / (count - 1);
    out.push_back({"truncated at byte " + std::to_string(cut),
                   std::vector<uint8_t>(valid.begin(), valid.begin() + cut), "TRL_GLB_TRUNCATED"});
  }
  return out;
}

std::vector<Variant> damaged_corpus(const SyntheticOptions& base) {
  const std::vector<uint8_t> object = format::object_archive_bytes(synthetic_object(base));
  format::WriteOptions raw_options;
  raw_options.lossless = false;
  const std::vector<uint8_t> raw =
      format::object_archive_bytes(synthetic_object(base), raw_options);
  const std::vector<uint8_t> light = format::light_archive_bytes(synthetic_light(base.level));
  const json oj = glb_json(object), rj = glb_json(raw), lj = glb_json(light);
  std::vector<Variant> v;
  auto bytes = [&](std::string name, std::string code, std::vector<uint8_t> b,
                   Severity s = Severity::kError) {
    v.push_back({std::move(name), std::move(b), std::move(code), s, {}});
  };
  auto edit = [&](std::string name, std::string code, const std::function<void(json&)>& change,
                  Severity s = Severity::kError, const std::vector<uint8_t>& base_bytes = {}) {
    const std::vector<uint8_t>& base = base_bytes.empty() ? object : base_bytes;
    json j = glb_json(base);
    change(j);
    v.push_back({std::move(name), with_json(base, j), std::move(code), s, {}});
  };

  // --- The GLB container.
  for (size_t cut : {size_t{0}, size_t{7}, size_t{12}, size_t{17}, size_t{100}, object.size() / 2,
                     object.size() - 1}) {
    bytes("truncated at byte " + std::to_string(cut), "TRL_GLB_TRUNCATED",
          std::vector<uint8_t>(object.begin(), object.begin() + cut));
  }
  {
    auto b = object;
    b[0] = 'x';
    bytes("wrong magic", "TRL_GLB_MAGIC", b);
    b = object;
    put32(b, 4, 1);
    bytes("GLB version 1", "TRL_GLB_VERSION", b);
    b = object;
    put32(b, 8, get32(b, 8) - 4);
    bytes("header length shorter than the file", "TRL_GLB_LENGTH_MISMATCH", b);
    b = object;
    put32(b, 8, get32(b, 8) + 1024);
    bytes("header length longer than the file", "TRL_GLB_TRUNCATED", b);
    b = object;
    put32(b, 12, get32(b, 12) - 2);
    bytes("JSON chunk length not a multiple of 4", "TRL_GLB_CHUNK_UNALIGNED", b);
    b = object;
    put32(b, 12, 0x7ffffff0u);
    bytes("JSON chunk length absurd", "TRL_GLB_CHUNK_OVERFLOW", b);
    b = object;
    put32(b, 16, format::kChunkBin);
    bytes("first chunk is BIN", "TRL_GLB_UNEXPECTED_CHUNK", b);
    b = object;
    const size_t bin_header = 20 + get32(b, 12);
    put32(b, bin_header, get32(b, bin_header) + 64);
    bytes("BIN chunk length past the end", "TRL_GLB_CHUNK_OVERFLOW", b);
    b = object;
    for (uint32_t w : {8u, 0x54584554u, 0u, 0u}) {  // an 8-byte "TEXT" chunk
      b.resize(b.size() + 4);
      put32(b, b.size() - 4, w);
    }
    put32(b, 8, static_cast<uint32_t>(b.size()));
    bytes("unknown chunk appended", "TRL_GLB_UNKNOWN_CHUNK", b, Severity::kWarning);
  }
  // --- Bit flips and JSON syntax.
  {
    auto b = object;
    b[20] ^= 0x04;  // '{' -> '\x7f'
    bytes("bit flip in the JSON's first byte", "TRL_JSON_INVALID", b);
    b = object;
    const size_t quote =
        20 + std::string(b.begin() + 20, b.begin() + 20 + get32(b, 12)).find("\"asset\"");
    b[quote] ^= 0x80;
    bytes("bit flip in a JSON key (invalid UTF-8)", "TRL_JSON_INVALID", b);
    const size_t codes = view_file_offset(object, band_view(oj, 0, 1, "codes"));
    b = object;
    b[codes + 17] ^= 0x10;
    bytes("bit flip in coefficient codes", "TRL_CHECKSUM_MISMATCH", b);
    b = object;
    b[view_file_offset(object, 0) + 40] ^= 0x01;
    bytes("bit flip in a Draco payload", "TRL_CHECKSUM_MISMATCH", b);
    b = object;
    b[view_file_offset(object, set_view(oj, 0, "roots")) + 3] ^= 0x20;
    bytes("bit flip in roots", "TRL_CHECKSUM_MISMATCH", b);
  }
  edit("JSON with a byte-order mark", "TRL_JSON_INVALID", [](json&) {});
  {
    auto& b =
        v.back().bytes;  // prepend a BOM inside the JSON chunk (replacing 3 spaces of padding)
    const uint32_t n = get32(b, 12);
    std::string text(b.begin() + 20, b.begin() + 20 + n);
    text = "\xef\xbb\xbf" + text.substr(0, text.find_last_not_of(' ') + 1);
    text.resize(n, ' ');
    std::copy(text.begin(), text.end(), b.begin() + 20);
  }
  // --- glTF JSON rules.
  edit("asset.version 3.0", "TRL_GLTF_ASSET", [](json& j) { j["asset"]["version"] = "3.0"; });
  edit("extensionsUsed lacks the extension", "TRL_EXTENSION_UNDECLARED",
       [](json& j) { j["extensionsUsed"] = {"KHR_draco_mesh_compression"}; });
  edit(
      "extension listed as required", "TRL_EXTENSION_REQUIRED",
      [](json& j) { j["extensionsRequired"].push_back(kExt); }, Severity::kWarning);
  edit("unknown required extension", "TRL_EXTENSION_UNSUPPORTED", [](json& j) {
    j["extensionsUsed"].push_back("KHR_future_thing");
    j["extensionsRequired"].push_back("KHR_future_thing");
  });
  edit("no root extension", "TRL_EXTENSION_MISSING", [](json& j) { j.erase("extensions"); });
  edit("missing Draco payload", "TRL_DRACO_MISSING", [](json& j) {
    j["meshes"][0]["primitives"][0]["extensions"].erase("KHR_draco_mesh_compression");
  });
  edit("Draco bufferView out of range", "TRL_GLTF_INDEX", [](json& j) {
    j["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["bufferView"] =
        9999;
  });
  edit("accessor counts differ from the Draco payload", "TRL_DRACO_COUNT_MISMATCH", [](json& j) {
    for (const auto& [s, a] : j["meshes"][0]["primitives"][0]["attributes"].items()) {
      j["accessors"][a.get<size_t>()]["count"] =
          j["accessors"][a.get<size_t>()]["count"].get<int>() + 1;
    }
  });
  edit("POSITION min differs from the decoded data", "TRL_DRACO_BOUNDS", [](json& j) {
    const size_t a = j["meshes"][0]["primitives"][0]["attributes"]["POSITION"];
    j["accessors"][a]["min"][1] = j["accessors"][a]["min"][1].get<double>() - 0.5;
  });
  edit("primitive mode POINTS", "TRL_GLTF_PRIMITIVE",
       [](json& j) { j["meshes"][0]["primitives"][0]["mode"] = 0; });
  edit(
      "node with a transform", "TRL_GLTF_NODE_TRANSFORM",
      [](json& j) {
        j["nodes"][0]["translation"] = {1, 0, 0};
      },
      Severity::kWarning);
  edit("bufferView beyond the buffer", "TRL_BUFFER_VIEW_BOUNDS", [](json& j) {
    j["bufferViews"][2]["byteOffset"] = j["buffers"][0]["byteLength"].get<uint64_t>();
  });
  edit("byteStride 3", "TRL_BUFFER_VIEW_STRIDE",
       [](json& j) { j["bufferViews"][2]["byteStride"] = 3; });
  edit("buffer byteLength not the BIN chunk's", "TRL_GLTF_BUFFER", [](json& j) {
    j["buffers"][0]["byteLength"] = j["buffers"][0]["byteLength"].get<uint64_t>() - 64;
  });
  // --- The extension: version, schema, references.
  edit("newer major version 2.0", "TRL_VERSION_UNSUPPORTED",
       [](json& j) { j["extensions"][kExt]["version"] = "2.0"; });
  edit("version not MAJOR.MINOR", "TRL_VERSION_INVALID",
       [](json& j) { j["extensions"][kExt]["version"] = "one"; });
  edit(
      "newer minor version 1.9", "TRL_VERSION_NEWER_MINOR",
      [](json& j) { j["extensions"][kExt]["version"] = "1.9"; }, Severity::kInfo);
  edit(
      "unknown property in a newer minor", "TRL_UNEXPECTED_PROPERTY",
      [](json& j) {
        j["extensions"][kExt]["version"] = "1.9";
        j["extensions"][kExt]["coefficientSets"][0]["hint"] = true;
      },
      Severity::kInfo);
  edit(
      "unknown property in this minor", "TRL_UNEXPECTED_PROPERTY",
      [](json& j) { j["extensions"][kExt]["basis"]["colour"] = "blue"; }, Severity::kWarning);
  edit("unknown encoding", "TRL_SCHEMA_VALUE",
       [](json& j) { j["extensions"][kExt]["coefficientSets"][0]["encoding"] = "snorm4"; });
  edit("basis level missing", "TRL_SCHEMA_REQUIRED",
       [](json& j) { j["extensions"][kExt]["basis"].erase("level"); });
  edit("itemCount is a string", "TRL_SCHEMA_TYPE",
       [](json& j) { j["extensions"][kExt]["coefficientSets"][0]["itemCount"] = "12"; });
  edit("basis level 9", "TRL_SCHEMA_VALUE_RANGE",
       [](json& j) { j["extensions"][kExt]["basis"]["level"] = 9; });
  edit("wrong basis checksum", "TRL_BASIS_CHECKSUM",
       [](json& j) { j["extensions"][kExt]["basis"]["areaChecksum"] = "0123456789abcdef"; });
  edit("unknown basis orientation", "TRL_BASIS_UNKNOWN",
       [](json& j) { j["extensions"][kExt]["basis"]["orientation"] = "trillium-octa-v1"; });
  edit("set level differs from the basis", "TRL_STRUCTURE",
       [](json& j) { j["extensions"][kExt]["coefficientSets"][1]["level"] = 2; });
  edit("bands do not partition the depths", "TRL_STRUCTURE",
       [](json& j) { j["extensions"][kExt]["coefficientSets"][0]["bands"][1]["depthBegin"] = 0; });
  edit("itemCount one too many", "TRL_VIEW_SIZE", [](json& j) {
    auto& s = j["extensions"][kExt]["coefficientSets"][0];
    s["itemCount"] = s["itemCount"].get<int>() + 1;
  });
  edit("absurd entryCount", "TRL_COUNT_MISMATCH", [](json& j) {
    j["extensions"][kExt]["coefficientSets"][0]["bands"][0]["entryCount"] = 4000000000u;
  });
  edit("set index out of range", "TRL_REFERENCE",
       [](json& j) { j["extensions"][kExt]["visibility"][0]["coefficients"] = 99; });
  edit("set used twice", "TRL_SET_SHARED", [](json& j) {
    j["extensions"][kExt]["lobes"][1]["slices"] = j["extensions"][kExt]["lobes"][0]["slices"];
  });
  edit("material lobe out of range", "TRL_REFERENCE",
       [](json& j) { j["materials"][0]["extensions"][kExt]["lobes"][1] = 99; });
  edit("primitive visibility out of range", "TRL_REFERENCE",
       [](json& j) { j["meshes"][0]["primitives"][0]["extensions"][kExt]["visibility"] = 99; });
  edit("view grid slices differ from the set", "TRL_COUNT_MISMATCH",
       [](json& j) { j["extensions"][kExt]["lobes"][1]["views"]["resolution"] = 5; });
  edit("albedo on a constant lobe", "TRL_DATA_LOBE_ALBEDO", [](json& j) {
    j["extensions"][kExt]["lobes"][0]["albedo"] = {0.5, 0.5};
  });
  edit("albedo beyond float32", "TRL_DATA_LOBE_ALBEDO",
       [](json& j) { j["extensions"][kExt]["lobes"][1]["albedo"][3] = 1e39; });
  edit("negative albedo", "TRL_SCHEMA_VALUE_RANGE",
       [](json& j) { j["extensions"][kExt]["lobes"][1]["albedo"][0] = -0.1; });
  edit("albedo of one sample", "TRL_SCHEMA_ARRAY_LENGTH",
       [](json& j) { j["extensions"][kExt]["lobes"][1]["albedo"] = {0.5}; });
  edit("wrong checksum", "TRL_CHECKSUM_MISMATCH",
       [](json& j) { j["bufferViews"][5]["extensions"][kExt]["checksum"] = "00000000deadbeef"; });
  edit("checksum removed", "TRL_CHECKSUM_MISSING",
       [](json& j) { j["bufferViews"][5].erase("extensions"); });
  edit("decodedByteLength beyond the ratio cap", "TRL_COMPRESSION_RATIO", [](json& j) {
    for (auto& b : j["bufferViews"]) {
      if (b["extensions"][kExt].value("compression", "") == "zstd") {
        b["extensions"][kExt]["decodedByteLength"] = uint64_t{1} << 40;
        break;
      }
    }
  });
  // --- Integers, parsed once through the checked path: huge floats, beyond uint32 and int64,
  // negative and fractional values on every id and count of the extension. The schema bounds
  // each (glTFid: 0..2^20 - 1), so none reaches a conversion.
  {
    struct Field {
      std::string pointer;
      const std::vector<uint8_t>* base;
    };
    const std::string e = "/extensions/" + kExt;
    const std::string prim = "/meshes/0/primitives/0" + e;
    const std::vector<Field> ids = {
        {prim + "/visibility", &object},
        {"/materials/0" + e + "/lobes/0", &object},
        {"/materials/0" + e + "/weightTexture", &object},
        {e + "/visibility/0/coverage", &object},
        {e + "/visibility/0/coefficients", &object},
        {e + "/lobes/0/slices", &object},
        {e + "/weightTextures/0/bufferView", &object},
        {e + "/coefficientSets/0/roots", &object},
        {e + "/coefficientSets/0/rootScales", &object},
        {e + "/coefficientSets/0/scales", &object},
        {e + "/coefficientSets/0/bands/1/offsets", &object},
        {e + "/coefficientSets/0/bands/1/nodes", &object},
        {e + "/coefficientSets/0/bands/1/codes", &object},
        {e + "/lighting/rotationTable/coefficients", &light},
        {e + "/lighting/prefiltered/bufferView", &light},
    };
    const std::vector<Field> counts = {
        {prim + "/atlasTexCoord", &object},
        {e + "/basis/level", &object},
        {e + "/coefficientSets/0/itemCount", &object},
        {e + "/coefficientSets/0/level", &object},
        {e + "/coefficientSets/0/bands/0/depthBegin", &object},
        {e + "/coefficientSets/0/bands/0/depthEnd", &object},
        {e + "/coefficientSets/0/bands/2/entryCount", &object},
        {e + "/visibility/0/width", &object},
        {e + "/visibility/0/height", &object},
        {e + "/lobes/1/views/resolution", &object},
        {e + "/weightTextures/0/width", &object},
        {e + "/weightTextures/0/lobeCount", &object},
        {e + "/lighting/rotationTable/dims/0", &light},
        {e + "/lighting/prefiltered/baseSize", &light},
        {e + "/lighting/prefiltered/mipCount", &light},
    };
    // The view fields of the first compressed bufferView (elementSize, decodedByteLength).
    for (size_t i = 0; i < oj["bufferViews"].size(); ++i) {
      const json& x = oj["bufferViews"][i]["extensions"][kExt];
      if (x.value("compression", "") == "zstd" && x.contains("elementSize")) {
        const std::string vp = "/bufferViews/" + std::to_string(i) + e;
        v.push_back({"elementSize 1e19 at " + vp, {}, "TRL_SCHEMA_VALUE_RANGE"});
        json j = oj;
        j[json::json_pointer(vp + "/elementSize")] = 1e19;
        v.back().bytes = with_json(object, j);
        j = oj;
        j[json::json_pointer(vp + "/decodedByteLength")] = 1e300;
        v.push_back(
            {"decodedByteLength 1e300 at " + vp, with_json(object, j), "TRL_SCHEMA_VALUE_RANGE"});
        break;
      }
    }
    struct Bad {
      const char* text;
      json value;
      const char* code;
    };
    const std::vector<Bad> bad_ids = {{"1e19", 1e19, "TRL_SCHEMA_VALUE_RANGE"},
                                      {"1e300", 1e300, "TRL_SCHEMA_VALUE_RANGE"},
                                      {"2^32", uint64_t{1} << 32, "TRL_SCHEMA_VALUE_RANGE"},
                                      {"2^64 - 1", ~uint64_t{0}, "TRL_SCHEMA_VALUE_RANGE"},
                                      {"2^20", 1 << 20, "TRL_SCHEMA_VALUE_RANGE"},
                                      {"-1", -1, "TRL_SCHEMA_VALUE_RANGE"},
                                      {"2.5", 2.5, "TRL_SCHEMA_TYPE"}};
    for (const Field& f : ids) {
      for (const Bad& b : bad_ids) {
        json j = glb_json(*f.base);
        j[json::json_pointer(f.pointer)] = b.value;
        v.push_back(
            {std::string("id ") + b.text + " at " + f.pointer, with_json(*f.base, j), b.code});
      }
    }
    const std::vector<Bad> bad_counts = {{"1e19", 1e19, "TRL_SCHEMA_VALUE_RANGE"},
                                         {"2^64 - 1", ~uint64_t{0}, "TRL_SCHEMA_VALUE_RANGE"},
                                         {"-1", -1, "TRL_SCHEMA_VALUE_RANGE"},
                                         {"0.5", 0.5, "TRL_SCHEMA_TYPE"}};
    for (const Field& f : counts) {
      for (const Bad& b : bad_counts) {
        json j = glb_json(*f.base);
        j[json::json_pointer(f.pointer)] = b.value;
        v.push_back(
            {std::string("count ") + b.text + " at " + f.pointer, with_json(*f.base, j), b.code});
      }
    }
  }
  // --- Unchecked values: lobe weights, the light's default intensity and rotation.
  {
    json j = oj;
    json* weights = nullptr;
    for (auto& m : j["materials"]) {
      if (m["extensions"][kExt].contains("lobeWeights")) {
        weights = &m["extensions"][kExt]["lobeWeights"];
        break;
      }
    }
    if (weights) {
      const json saved = *weights;
      for (const auto& [text, value] : std::vector<std::pair<std::string, double>>{
               {"1e39 (beyond float32)", 1e39}, {"negative", -0.25}, {"-1e300", -1e300}}) {
        (*weights)[0][1] = value;
        v.push_back({"lobe weight " + text, with_json(object, j), "TRL_SCHEMA_VALUE_RANGE"});
        *weights = saved;
      }
      (*weights)[0][2] = "NaN";
      v.push_back({"lobe weight a string", with_json(object, j), "TRL_SCHEMA_TYPE"});
    }
  }
  edit(
      "intensity 1e39 (beyond float32)", "TRL_SCHEMA_VALUE_RANGE",
      [](json& j) { j["extensions"][kExt]["lighting"]["intensity"] = 1e39; }, Severity::kError,
      light);
  edit(
      "negative intensity", "TRL_SCHEMA_VALUE_RANGE",
      [](json& j) { j["extensions"][kExt]["lighting"]["intensity"] = -1.0; }, Severity::kError,
      light);
  edit(
      "rotationDegrees 1e300", "TRL_SCHEMA_VALUE_RANGE",
      [](json& j) { j["extensions"][kExt]["lighting"]["rotationDegrees"] = 1e300; },
      Severity::kError, light);
  edit(
      "rotationDegrees 720", "TRL_SCHEMA_VALUE_RANGE",
      [](json& j) { j["extensions"][kExt]["lighting"]["rotationDegrees"] = 720; }, Severity::kError,
      light);
  // --- What the player refuses, the validator reports (one definition of a valid archive).
  edit(
      "Hopf rotation grid of depth 7", "TRL_STRUCTURE",
      [](json& j) { j["extensions"][kExt]["lighting"]["rotationTable"]["dims"][0] = 7; },
      Severity::kError, light);
  edit(
      "Euler rotation grid with one beta node", "TRL_STRUCTURE",
      [](json& j) {
        auto& t = j["extensions"][kExt]["lighting"]["rotationTable"];
        t["grid"] = "euler-zyz";
        t["dims"] = {4, 1, 4};
      },
      Severity::kError, light);
  edit(
      "prefiltered baseSize not a power of two", "TRL_STRUCTURE",
      [](json& j) {
        auto& e = j["extensions"][kExt]["lighting"]["prefiltered"];
        e["baseSize"] = e["baseSize"].get<int>() - 1;
      },
      Severity::kError, light);
  edit("visibility texture covering no texel", "TRL_STRUCTURE", [](json& j) {
    j["extensions"][kExt]["coefficientSets"]
     [j["extensions"][kExt]["visibility"][0]["coefficients"].get<size_t>()]["itemCount"] = 0;
  });
  edit("material blending 44 lobe slices", "TRL_LIMIT", [](json& j) {
    // Lobe 1 has a view grid (4 slices blended per pixel): 11 of it make 44 > 40.
    auto& m = j["materials"][0]["extensions"][kExt];
    m["lobes"] = json::array();
    m["lobeWeights"] = json::array();
    for (int k = 0; k < 11; ++k) {
      m["lobes"].push_back(1);
      m["lobeWeights"].push_back({0.1, 0.1, 0.1});
    }
    m.erase("weightTexture");
  });
  // --- The resource budget.
  {
    // 1.1 GiB decoded from a file of about 100 KiB.
    v.push_back({"one 16 MiB weight view shared by 70 weight textures",
                 shared_view_bomb(object, 70), "TRL_LIMIT_DECODED_BYTES"});
    // The same view shared by every other kind of reference: each counts once per reference.
    const json prim = oj["meshes"][0]["primitives"][0];
    const json texture = oj["extensions"][kExt]["visibility"][0];
    const json set = oj["extensions"][kExt]["coefficientSets"][0];
    auto as_coverage = [&](json& j, size_t view, int) {
      json t = texture;
      t["coverage"] = view;
      j["extensions"][kExt]["visibility"].push_back(t);
    };
    auto as_geometry = [&](json& j, size_t view, int) {
      json q = prim;
      q["extensions"]["KHR_draco_mesh_compression"]["bufferView"] = view;
      j["meshes"][0]["primitives"].push_back(q);
    };
    // An unused copy of coefficient set `c` whose roots, scales and band views are all
    // the bomb.
    auto unused_set_on = [](json c, size_t view) {
      for (const char* key : {"roots", "rootScales", "scales"}) {
        if (c.contains(key)) c[key] = view;
      }
      for (json& b : c["bands"]) b["offsets"] = b["nodes"] = b["codes"] = view;
      return c;
    };
    auto as_set_views = [&](json& j, size_t view, int) {
      j["extensions"][kExt]["coefficientSets"].push_back(unused_set_on(set, view));
    };
    v.push_back({"one 16 MiB view as the coverage of 70 visibility textures",
                 shared_view_bomb(object, 70, as_coverage), "TRL_LIMIT_DECODED_BYTES"});
    v.push_back({"one 16 MiB view as the Draco payload of 70 primitives",
                 shared_view_bomb(object, 70, as_geometry), "TRL_LIMIT_DECODED_BYTES"});
    v.push_back({"one 16 MiB view as every view of 8 unused coefficient sets",
                 shared_view_bomb(object, 8, as_set_views), "TRL_LIMIT_DECODED_BYTES"});
    v.push_back({"one 16 MiB view shared by references of every kind",
                 shared_view_bomb(object, 24,
                                  [&](json& j, size_t view, int k) {
                                    if (k % 4 == 0) bomb_as_weights(j, view, k);
                                    if (k % 4 == 1) as_coverage(j, view, k);
                                    if (k % 4 == 2) as_geometry(j, view, k);
                                    if (k % 4 == 3) as_set_views(j, view, k);
                                  }),
                 "TRL_LIMIT_DECODED_BYTES"});
    // A light archive: the prefiltered map and the sets' views.
    const json light_set = lj["extensions"][kExt]["coefficientSets"][0];
    v.push_back({"one 16 MiB view as a light's prefiltered map and every view of 8 sets",
                 shared_view_bomb(light, 8,
                                  [&](json& j, size_t view, int) {
                                    j["extensions"][kExt]["lighting"]["prefiltered"]["bufferView"] =
                                        view;
                                    j["extensions"][kExt]["coefficientSets"].push_back(
                                        unused_set_on(light_set, view));
                                  }),
                 "TRL_LIMIT_DECODED_BYTES"});
  }
  {
    // Budgets lowered below what the valid object needs.
    format::ResourceBudget small;
    small.decoded_bytes = 4096;
    v.push_back({"decoded bytes beyond a budget of 4 KiB",
                 object,
                 "TRL_LIMIT_DECODED_BYTES",
                 Severity::kError,
                 {},
                 small});
    format::ResourceBudget few;
    few.decompressions = 2;
    v.push_back({"more decompressions than a budget of 2",
                 object,
                 "TRL_LIMIT_DECOMPRESSIONS",
                 Severity::kError,
                 {},
                 few});
    format::ResourceBudget texels;
    texels.atlas_texels = 255;
    v.push_back({"atlas texels beyond a budget of 255",
                 object,
                 "TRL_LIMIT_ATLAS_TEXELS",
                 Severity::kError,
                 {},
                 texels});
  }
  edit("visibility texture of 16384 x 16384 texels", "TRL_LIMIT_ATLAS_TEXELS", [](json& j) {
    auto& t = j["extensions"][kExt]["visibility"][0];
    t["width"] = t["height"] = 16384;
  });
  {
    // A zstd frame that does not declare its content size, in place of the weights' view.
    json j = oj;
    json& w = j["extensions"][kExt]["weightTextures"][0];
    const size_t bytes =
        w["width"].get<size_t>() * w["height"].get<size_t>() * w["lobeCount"].get<size_t>() * 8;
    size_t view = 0;
    const std::vector<uint8_t> frame = zstd_frame_without_size(std::vector<uint8_t>(bytes, 0));
    std::vector<uint8_t> b = with_appended_view(
        object, j, frame, {{"compression", "zstd"}, {"decodedByteLength", bytes}}, &view);
    j["extensions"][kExt]["weightTextures"][0]["bufferView"] = view;
    v.push_back({"zstd frame without a content size", with_json(b, j), "TRL_COMPRESSION_INVALID"});
  }
  // --- The data (archive without the lossless stage, views re-signed after the damage).
  auto data = [&](std::string name, std::string code, size_t view,
                  const std::function<void(uint8_t*, size_t)>& change,
                  Severity s = Severity::kError) {
    v.push_back({std::move(name), patch_view(raw, view, change), std::move(code), s, {}});
  };
  data("NaN coefficient", "TRL_DATA_NON_FINITE", band_view(rj, 3, 1, "codes"),
       [](uint8_t* p, size_t) {
         const float nan = NAN;
         std::memcpy(p + 8, &nan, 4);
       });
  {
    // Bad data where a streaming player reads late: the last band of a visibility set.
    const size_t set = rj["extensions"][kExt]["visibility"][0]["coefficients"].get<size_t>();
    const size_t last = rj["extensions"][kExt]["coefficientSets"][set]["bands"].size() - 1;
    data("node id beyond the level in the last band of a visibility set", "TRL_DATA_NODE_RANGE",
         band_view(rj, set, last, "nodes"), [](uint8_t* p, size_t n) {
           const uint32_t beyond = 0x00ffffffu;
           std::memcpy(p + n - 4, &beyond, 4);  // the last entry: ids ascend, so it stays sorted
         });
  }
  {
    // Bad data in a set nothing uses: a copy of set 0 whose roots are a new view holding an Inf.
    json j = rj;
    json c = j["extensions"][kExt]["coefficientSets"][0];
    const size_t roots = c["roots"].get<size_t>();
    const size_t at = view_file_offset(raw, roots);
    std::vector<uint8_t> bytes(
        raw.begin() + at, raw.begin() + at + rj["bufferViews"][roots]["byteLength"].get<size_t>());
    const uint16_t inf = 0x7c00;
    std::memcpy(bytes.data(), &inf, 2);
    size_t view = 0;
    json ext = rj["bufferViews"][roots]["extensions"][kExt];
    ext.erase("checksum");
    const std::vector<uint8_t> b = with_appended_view(raw, j, bytes, ext, &view);
    c["roots"] = view;
    j["extensions"][kExt]["coefficientSets"].push_back(c);
    // Neither the validator nor the runtime reads a set that nothing uses (a warning), so the
    // file is valid and renders: one definition, and nothing fails later in a session.
    v.push_back({"infinite root in a set nothing uses", with_json(b, j), "TRL_SET_UNUSED",
                 Severity::kWarning});
  }
  edit("entryCount one less than the band's views hold", "TRL_VIEW_SIZE", [](json& j) {
    auto& b = j["extensions"][kExt]["coefficientSets"][0]["bands"][1];
    b["entryCount"] = b["entryCount"].get<uint64_t>() - 1;
  });
  data("infinite float16 root", "TRL_DATA_NON_FINITE", set_view(rj, 2, "roots"),
       [](uint8_t* p, size_t) {
         const uint16_t inf = 0x7c00;
         std::memcpy(p + 2, &inf, 2);
       });
  {  // Swap two nodes of one item (the first item with two entries in band 2).
    const std::vector<uint8_t> off_bytes(
        raw.begin() + view_file_offset(raw, band_view(rj, 0, 2, "offsets")), raw.end());
    size_t first = 0;
    for (size_t i = 0;; ++i) {
      if (get32(off_bytes, 4 * (i + 1)) - get32(off_bytes, 4 * i) >= 2) {
        first = get32(off_bytes, 4 * i);
        break;
      }
    }
    data("unsorted node ids", "TRL_DATA_NODE_ORDER", band_view(rj, 0, 2, "nodes"),
         [first](uint8_t* p, size_t) {
           uint32_t a, b;
           std::memcpy(&a, p + 4 * first, 4);
           std::memcpy(&b, p + 4 * first + 4, 4);
           std::memcpy(p + 4 * first, &b, 4);
           std::memcpy(p + 4 * first + 4, &a, 4);
         });
  }
  data("node id beyond the level", "TRL_DATA_NODE_RANGE", band_view(rj, 0, 2, "nodes"),
       [](uint8_t* p, size_t n) {
         const uint32_t big = 1u << 30;
         std::memcpy(p + n - 4, &big, 4);
       });
  data("node of the wrong depth", "TRL_DATA_NODE_DEPTH", band_view(rj, 0, 0, "nodes"),
       [](uint8_t* p, size_t) {
         uint32_t id;  // a depth-0 wavelet; id + 1 is its first child, of depth 1: not band 0's
         std::memcpy(&id, p, 4);
         ++id;
         std::memcpy(p, &id, 4);
       });
  data("offsets decrease", "TRL_DATA_OFFSETS", band_view(rj, 0, 1, "offsets"),
       [](uint8_t* p, size_t) {
         const uint32_t big = 1000000;
         std::memcpy(p + 8, &big, 4);
       });
  data("snorm scale zero", "TRL_DATA_SCALE", set_view(rj, 0, "scales"), [](uint8_t* p, size_t) {
    const float zero = 0.0f;
    std::memcpy(p + 4, &zero, 4);
  });
  data("snorm scale NaN", "TRL_DATA_SCALE", set_view(rj, 1, "rootScales"), [](uint8_t* p, size_t) {
    const float nan = NAN;
    std::memcpy(p, &nan, 4);
  });
  data(
      "snorm code -32768", "TRL_DATA_SNORM_MIN", band_view(rj, 0, 1, "codes"),
      [](uint8_t* p, size_t) {
        const int16_t lowest = INT16_MIN;
        std::memcpy(p, &lowest, 2);
      },
      Severity::kWarning);
  data("coverage bit cleared", "TRL_COUNT_MISMATCH",
       rj["extensions"][kExt]["visibility"][0]["coverage"].get<size_t>(), [](uint8_t* p, size_t n) {
         for (size_t i = 0; i < n; ++i) {
           if (p[i]) {
             p[i] &= static_cast<uint8_t>(p[i] - 1);
             return;
           }
         }
       });
  data("negative weight", "TRL_DATA_NEGATIVE_WEIGHT",
       rj["extensions"][kExt]["weightTextures"][0]["bufferView"].get<size_t>(),
       [](uint8_t* p, size_t) {
         const uint16_t minus_half = 0xb800;  // -0.5 in a texel's G
         std::memcpy(p + 2, &minus_half, 2);
       });
  data("NaN weight", "TRL_DATA_NON_FINITE",
       rj["extensions"][kExt]["weightTextures"][0]["bufferView"].get<size_t>(),
       [](uint8_t* p, size_t) {
         const uint16_t nan = 0x7e00;
         std::memcpy(p + 6, &nan, 2);
       });
  data("corrupt Draco payload, re-signed", "TRL_DRACO_DECODE",
       rj["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["bufferView"]
           .get<size_t>(),
       [](uint8_t* p, size_t n) {
         for (size_t i = 8; i < n; ++i) p[i] = 0xff;
       });
  {  // A zstd frame damaged and re-signed.
    size_t view = 0;
    for (size_t i = 0; i < oj["bufferViews"].size(); ++i) {
      if (oj["bufferViews"][i]["extensions"][kExt].value("compression", "") == "zstd") {
        view = i;
        break;
      }
    }
    v.push_back({"corrupt zstd frame, re-signed",
                 patch_view(object, view,
                            [](uint8_t* p, size_t n) {
                              for (size_t i = n / 2; i < n; ++i) p[i] ^= 0x5a;
                            }),
                 "TRL_COMPRESSION_INVALID",
                 Severity::kError,
                 {}});
  }
  {  // Coverage padding: an atlas whose texel count is not a multiple of 8.
    SyntheticOptions o = base;
    o.atlas_size = 15;
    const std::vector<uint8_t> odd = format::object_archive_bytes(synthetic_object(o), raw_options);
    const json j = glb_json(odd);
    v.push_back({"coverage padding bits set",
                 patch_view(odd, j["extensions"][kExt]["visibility"][0]["coverage"].get<size_t>(),
                            [](uint8_t* p, size_t n) { p[n - 1] |= 0x80; }),
                 "TRL_DATA_COVERAGE_PADDING",
                 Severity::kWarning,
                 {}});
  }
  // --- The light archive, alone and with an object.
  edit(
      "rotation table items differ from its samples", "TRL_COUNT_MISMATCH",
      [](json& j) { j["extensions"][kExt]["lighting"]["rotationTable"]["dims"][1] = 4; },
      Severity::kError, light);
  edit(
      "prefiltered mipCount beyond the chain", "TRL_STRUCTURE",
      [](json& j) { j["extensions"][kExt]["lighting"]["prefiltered"]["mipCount"] = 9; },
      Severity::kError, light);
  edit(
      "a light archive without lighting", "TRL_SCHEMA_REQUIRED",
      [](json& j) { j["extensions"][kExt].erase("lighting"); }, Severity::kError, light);
  {
    // Another level of the same basis nests (TRL_COMPAT_LEVELS, info); another construction
    // does not.
    Variant levels{"object and light of different basis levels", object, "TRL_COMPAT_LEVELS",
                   Severity::kInfo, format::light_archive_bytes(synthetic_light(base.level - 1))};
    v.push_back(std::move(levels));
    json j = glb_json(light);
    j["extensions"][kExt]["basis"]["wavelet"] = "another-haar-v1";
    Variant pair{"object and light of different wavelet constructions", object, "TRL_COMPAT_BASIS",
                 Severity::kError, with_json(light, j)};
    v.push_back(std::move(pair));
  }
  return v;
}

}  // namespace trillium::testing
