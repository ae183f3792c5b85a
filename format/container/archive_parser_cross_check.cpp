// Sizes and cross-references of the extension, once every part is parsed: each coefficient
// set's arrays against its counts, the kinds' contents, unused sets, and the references of
// materials and primitives into the extension's arrays.
#include <string>

#include "format/basis/haar_basis.h"
#include "format/container/archive_parser.h"
#include "format/container/archive_parser_json.h"
#include "format/container/json_io.h"
#include "format/container/limits.h"

namespace trillium::format::detail {

using nlohmann::json;

// The order of the steps is the order of the findings (the reader throws at the first error).
void ArchiveParser::cross_check(Diagnostics& diag) {
  const json& ext = p_.json["extensions"][kExtensionName];
  set_references_.assign(p_.sets.size(), 0);
  for (SetInfo& s : p_.sets) {
    check_set_sizes(s, diag);
    fill_set_layout(s);
  }
  check_draco_checksums(diag);
  parse_visibility(ext, diag);
  parse_lobes(ext, diag);
  parse_weight_textures(ext, diag);
  parse_lighting(ext, diag);
  check_kind_contents(ext, diag);
  check_unused_sets(diag);
  for (size_t m = 0; m < p_.materials.size(); ++m) check_material_references(m, diag);
  for (PrimitiveInfo& prim : p_.primitives) check_primitive_references(prim, diag);
}

// Sizes of a set's arrays: the roots, the scales its encoding has, and each band's arrays.
void ArchiveParser::check_set_sizes(SetInfo& s, Diagnostics& diag) const {
  const uint64_t eb = encoding_bytes(s.encoding);
  const bool scaled = encoding_has_scales(s.encoding);
  bool ok = s.usable;
  ok &= check_view_ref(s.roots, uint64_t{s.item_count} * basis::kRootCount * eb,
                       s.pointer + "/roots", "roots", diag);
  ok &= check_view_ref(s.root_scales, scaled ? uint64_t{s.item_count} * 4 : 0,
                       s.pointer + "/rootScales", "root scales", diag);
  ok &= check_view_ref(s.scales, scaled ? uint64_t{s.item_count} * 4 : 0, s.pointer + "/scales",
                       "scales", diag);
  for (const BandInfo& b : s.bands) ok &= check_band_sizes(s, b, diag);
  s.usable = ok;
}

bool ArchiveParser::check_band_sizes(const SetInfo& s, const BandInfo& b, Diagnostics& diag) const {
  const uint64_t eb = encoding_bytes(s.encoding);
  const uint64_t max_entries = s.item_count * band_node_count(b.depth_begin, b.depth_end);
  if (b.entry_count > max_entries || (s.dense && b.entry_count != max_entries)) {
    diag.report(
        "TRL_COUNT_MISMATCH", b.pointer + "/entryCount",
        "entryCount " + std::to_string(b.entry_count) + (s.dense ? " must be " : " exceeds ") +
            std::to_string(max_entries) + " (" + std::to_string(s.item_count) + " items x " +
            std::to_string(band_node_count(b.depth_begin, b.depth_end)) + " nodes of the band)");
    return false;
  }
  bool ok = true;
  if (s.dense && (b.offsets >= 0 || b.nodes >= 0)) {
    diag.report("TRL_STRUCTURE", b.pointer, "a dense band has no offsets or nodes");
    ok = false;
  }
  if (!s.dense) {
    ok &= check_view_ref(b.offsets, (uint64_t{s.item_count} + 1) * 4, b.pointer + "/offsets",
                         "band offsets", diag);
    ok &= check_view_ref(b.nodes, b.entry_count * 4, b.pointer + "/nodes", "band nodes", diag);
  }
  ok &= check_view_ref(b.codes, b.entry_count * 3 * eb, b.pointer + "/codes", "band codes", diag);
  return ok;
}

// The set's layout as the readers see it: counts, encoding and each band's stored bytes.
void ArchiveParser::fill_set_layout(SetInfo& s) const {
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

void ArchiveParser::check_draco_checksums(Diagnostics& diag) const {
  for (const PrimitiveInfo& prim : p_.primitives) {
    if (prim.draco_view >= 0 && !p_.views[prim.draco_view].has_checksum) {
      diag.report(
          "TRL_CHECKSUM_MISSING", json_pointer("/bufferViews", prim.draco_view),
          std::string("the Draco payload's bufferView has no ") + kExtensionName + " checksum");
    }
  }
}

// What each kind may hold.
void ArchiveParser::check_kind_contents(const json& ext, Diagnostics& diag) const {
  const bool object = p_.kind == ArchiveKind::kObject;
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
}

void ArchiveParser::check_unused_sets(Diagnostics& diag) const {
  for (size_t s = 0; s < p_.sets.size(); ++s) {
    if (set_references_[s] == 0) {
      diag.report("TRL_SET_UNUSED", p_.sets[s].pointer,
                  "no visibility texture, lobe or table uses this set");
    }
  }
}

// A material's lobes, its per-pixel cost, and its weights (fixed or a texture).
void ArchiveParser::check_material_references(size_t m, Diagnostics& diag) const {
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

// A primitive's visibility texture, and that its material's weight texture matches it.
void ArchiveParser::check_primitive_references(PrimitiveInfo& prim, Diagnostics& diag) const {
  const std::string eptr = prim.pointer + "/extensions/" + kExtensionName + "/visibility";
  if (prim.visibility >= 0 && static_cast<size_t>(prim.visibility) >= p_.visibility.size()) {
    diag.report("TRL_REFERENCE", eptr,
                "visibility texture " + std::to_string(prim.visibility) + " of " +
                    std::to_string(p_.visibility.size()));
    prim.usable = false;
    return;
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

}  // namespace trillium::format::detail
