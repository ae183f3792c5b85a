// The TRILLIUM_prt_relighting extension: the root object (version, schema, kind, basis,
// coefficient sets) and the extension objects on the glTF's bufferViews, materials and
// primitives. The arrays that own coefficient sets are read in archive_parser_owners.cpp.
#include <string>
#include <utility>

#include "format/basis/haar_basis.h"
#include "format/basis/icosahedron.h"
#include "format/container/archive_parser.h"
#include "format/container/archive_parser_json.h"
#include "format/container/json_io.h"
#include "format/container/json_schema.h"
#include "format/container/limits.h"

namespace trillium::format::detail {

using nlohmann::json;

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
  if (!parse_extension_version(*ext, diag)) return false;
  if (!SchemaSet::embedded().check("glTF.TRILLIUM_prt_relighting.schema.json", *ext, kExtPointer,
                                   diag, schema_options_)) {
    return false;
  }
  p_.kind = (*ext)["archive"] == "light" ? ArchiveKind::kLight : ArchiveKind::kObject;
  if (const json* b = member(*ext, "bakeInfo")) p_.bake_info = *b;

  if (!parse_basis(*ext, diag)) return false;
  if (!parse_sets(*ext, diag)) return false;
  cross_check(diag);
  check_budget(diag);
  return true;
}

// The version decides how to read everything else, so it comes before the schema.
bool ArchiveParser::parse_extension_version(const json& ext, Diagnostics& diag) {
  const json* version = member(ext, "version");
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
  return true;
}

bool ArchiveParser::parse_basis(const json& ext, Diagnostics& diag) {
  const json& b = ext["basis"];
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
  return true;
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

void ArchiveParser::parse_buffer_view_extension(const json& ext, const std::string& eptr,
                                                BufferViewInfo& info, Diagnostics& diag) const {
  if (!SchemaSet::embedded().check("bufferView.TRILLIUM_prt_relighting.schema.json", ext, eptr,
                                   diag, schema_options_)) {
    info.usable = false;
    return;
  }
  JsonFields f(diag);
  info.has_checksum = parse_checksum_hex(ext.value("checksum", std::string()), &info.checksum);
  parse_compression(ext.value("compression", std::string("none")), &info.compression);
  parse_filter(ext.value("filter", std::string("none")), &info.filter);
  if (!read_integer(f, ext, "elementSize", eptr, false, 1, 16, &info.element_size)) {
    info.usable = false;
  }
  if (info.compression != Compression::kNone) {
    info.decoded_length = 0;
    if (!read_integer(f, ext, "decodedByteLength", eptr, true, 0, int64_t{1} << 44,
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

// The material's lobes (ids checked in cross_check()), their fixed weights and weight texture.
void ArchiveParser::parse_material_extension(const json& ext, const std::string& eptr,
                                             Material& out, Diagnostics& diag) const {
  if (!used_.count(kExtensionName)) {
    diag.report("TRL_EXTENSION_UNDECLARED", eptr,
                std::string(kExtensionName) + " is not in extensionsUsed");
  }
  if (!SchemaSet::embedded().check("material.TRILLIUM_prt_relighting.schema.json", ext, eptr, diag,
                                   schema_options_)) {
    return;
  }
  JsonFields f(diag);
  const json& lobes = ext["lobes"];
  for (size_t k = 0; k < lobes.size(); ++k) {
    int64_t id = -1;
    f.integer_value(lobes[k], json_pointer(eptr + "/lobes", k), 0, limits::kMaxId, &id);
    out.lobes.push_back(static_cast<int>(id));
  }
  // The schema bounds each weight to [0, FLT_MAX], so the float32 is finite and >= 0.
  if (const json* w = member(ext, "lobeWeights")) {
    for (const json& v : *w)
      out.lobe_weights.emplace_back(v[0].get<float>(), v[1].get<float>(), v[2].get<float>());
  }
  read_integer(f, ext, "weightTexture", eptr, false, 0, limits::kMaxId, &out.weight_texture);
}

bool ArchiveParser::parse_primitive_extension(const json& prim, PrimitiveInfo& info,
                                              Diagnostics& diag) const {
  const std::string& ptr = info.pointer;
  const json* ours = extension_of(prim, kExtensionName);
  if (!ours) {
    diag.report("TRL_GLTF_PRIMITIVE", ptr + "/extensions",
                std::string("the primitive has no ") + kExtensionName + " object (atlasTexCoord)");
    return false;
  }
  const std::string eptr = ptr + "/extensions/" + kExtensionName;
  if (!SchemaSet::embedded().check("mesh.primitive.TRILLIUM_prt_relighting.schema.json", *ours,
                                   eptr, diag, schema_options_)) {
    return false;
  }
  JsonFields f(diag);
  bool ok = read_integer(f, *ours, "atlasTexCoord", eptr, true, 0, 1, &info.atlas_texcoord);
  ok &= read_id(f, *ours, "visibility", eptr, false, &info.visibility);
  return ok;
}

}  // namespace trillium::format::detail
