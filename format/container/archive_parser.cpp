// Structure checks of an archive: GLB, glTF JSON, extension (version, schema, references, sizes).
// This file reads the JSON chunk and runs the steps; the steps live beside it:
//
//   archive_parser_gltf.cpp         the glTF core (asset, buffers, bufferViews, accessors,
//                                   materials, meshes and Draco, nodes, scenes)
//   archive_parser_extension.cpp    TRILLIUM_prt_relighting: version, basis, coefficient sets, and
//                                   its objects on bufferViews, materials and primitives
//   archive_parser_owners.cpp       the extension's arrays that own sets: visibility, lobes,
//                                   weight textures, lighting
//   archive_parser_cross_check.cpp  sizes and cross-references, once everything is parsed
//   archive_parser_budget.cpp       the resource budget
#include "format/container/archive_parser.h"

#include <algorithm>
#include <string_view>
#include <utility>

#include "format/container/archive_parser_json.h"
#include "format/container/json_io.h"
#include "format/container/limits.h"

namespace trillium::format::detail {

using nlohmann::json;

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

bool read_index(JsonFields& f, Diagnostics& diag, const json& obj, const char* key,
                const std::string& at, size_t size, bool required, int64_t* out) {
  if (!f.integer(obj, key, at, required, 0, INT64_MAX, out)) return false;
  if (*out >= 0 && static_cast<uint64_t>(*out) >= size) {
    diag.report("TRL_GLTF_INDEX", at + "/" + key,
                std::to_string(*out) + " refers to none of the " + std::to_string(size));
    *out = -1;
    return false;
  }
  return true;
}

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
