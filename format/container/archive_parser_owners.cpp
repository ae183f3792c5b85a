// The extension's arrays that own coefficient sets: visibility textures, BRDF lobes (and the
// weight textures that blend them), and the lighting's rotation table and prefiltered
// environment. Each claims its set as it is read, so a set with two owners or none is found
// (cross_check()).
#include <cmath>
#include <string>
#include <utility>

#include "format/container/archive_parser.h"
#include "format/container/archive_parser_json.h"
#include "format/container/json_io.h"
#include "format/container/limits.h"

namespace trillium::format::detail {

using nlohmann::json;

bool ArchiveParser::claim_set(int64_t set, const std::string& pointer, SetOwner owner, size_t index,
                              Diagnostics& diag) {
  if (set < 0 || static_cast<uint64_t>(set) >= p_.sets.size()) {
    diag.report("TRL_REFERENCE", pointer,
                "coefficient set " + std::to_string(set) + " of " + std::to_string(p_.sets.size()));
    return false;
  }
  if (++set_references_[set] > 1) {
    diag.report("TRL_SET_SHARED", pointer,
                "coefficient set " + std::to_string(set) + " is already used by another owner");
    return false;
  }
  p_.sets[set].layout.owner = owner;
  p_.sets[set].layout.owner_index = index;
  return true;
}

void ArchiveParser::parse_visibility(const json& ext, Diagnostics& diag) {
  const json* vis = member(ext, "visibility");
  if (!vis) return;
  JsonFields f(diag);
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
    if (!claim_set(info.set, info.pointer + "/coefficients", SetOwner::kVisibility, i, diag)) {
      info.set = -1;
    } else if (p_.sets[info.set].item_count == 0) {
      diag.report("TRL_STRUCTURE", info.pointer + "/coefficients",
                  "the visibility texture covers no texel (coefficient set " +
                      std::to_string(info.set) + " has no item): nothing could be shaded");
    }
    p_.visibility.push_back(std::move(info));
  }
}

void ArchiveParser::parse_lobes(const json& ext, Diagnostics& diag) {
  const json* lobes = member(ext, "lobes");
  if (!lobes) return;
  JsonFields f(diag);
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
    if (!claim_set(info.set, info.pointer + "/slices", SetOwner::kLobe, i, diag)) {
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

void ArchiveParser::parse_weight_textures(const json& ext, Diagnostics& diag) {
  const json* weights = member(ext, "weightTextures");
  if (!weights) return;
  JsonFields f(diag);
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

void ArchiveParser::parse_lighting(const json& ext, Diagnostics& diag) {
  const json* lighting = member(ext, "lighting");
  if (!lighting) return;
  const std::string lptr = kExtPointer + "/lighting";
  LightInfo& L = p_.light;
  L.intensity = lighting->value("intensity", 1.0);
  L.rotation_deg = lighting->value("rotationDegrees", 0.0);
  if (const json* t = member(*lighting, "rotationTable")) parse_rotation_table(*t, lptr, diag);
  if (const json* e = member(*lighting, "prefiltered")) parse_prefiltered(*e, lptr, diag);
}

void ArchiveParser::parse_rotation_table(const json& table, const std::string& lptr,
                                         Diagnostics& diag) {
  JsonFields f(diag);
  LightInfo& L = p_.light;
  L.has_table = true;
  L.table.grid = table["grid"].get<std::string>();
  const json& dims = table["dims"];
  for (size_t k = 0; k < dims.size(); ++k) {
    int64_t d = 0;
    f.integer_value(dims[k], json_pointer(lptr + "/rotationTable/dims", k), 0, 65536, &d);
    L.table.dims.push_back(static_cast<uint32_t>(d));
  }
  read_id(f, table, "coefficients", lptr + "/rotationTable", true, &L.table_set);
  const std::vector<uint32_t>& d = L.table.dims;
  const bool euler = L.table.grid == "euler-zyz";
  if (euler ? (d.size() == 3 && (d[0] < 1 || d[1] < limits::kMinEulerBetaNodes || d[2] < 1))
            : (d.size() == 2 && (d[0] > limits::kMaxHopfDepth || d[1] < 1))) {
    diag.report(
        "TRL_STRUCTURE", lptr + "/rotationTable/dims",
        std::string("the rotation grid's dims are outside what a runtime builds: ") +
            (euler ? "euler-zyz needs [>= 1, >= " + std::to_string(limits::kMinEulerBetaNodes) +
                         ", >= 1]"
                   : "hopf-icosa needs [0.." + std::to_string(limits::kMaxHopfDepth) + ", >= 1]"));
  }
  const uint64_t samples = L.table.sample_count();
  if (samples == 0 || samples > limits::kMaxRotationSamples) {
    diag.report("TRL_LIMIT", lptr + "/rotationTable/dims",
                "the grid has " + std::to_string(samples) + " rotation samples (1.." +
                    std::to_string(limits::kMaxRotationSamples) + " allowed)");
  }
  if (!claim_set(L.table_set, lptr + "/rotationTable/coefficients", SetOwner::kRotationTable, 0,
                 diag)) {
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

void ArchiveParser::parse_prefiltered(const json& prefiltered, const std::string& lptr,
                                      Diagnostics& diag) {
  JsonFields f(diag);
  LightInfo& L = p_.light;
  L.has_prefiltered = true;
  L.prefiltered.mapping = prefiltered["mapping"].get<std::string>();
  const std::string eptr = lptr + "/prefiltered";
  read_integer(f, prefiltered, "baseSize", eptr, true, 1, limits::kMaxTextureSide,
               &L.prefiltered.base_size);
  read_integer(f, prefiltered, "mipCount", eptr, true, 1, limits::kMaxMipCount,
               &L.prefiltered.mip_count);
  read_id(f, prefiltered, "bufferView", eptr, true, &L.prefiltered_view);
  // The schema asks for a number > 0; a float32 must also hold it (1e39 would be infinite).
  const double scale = prefiltered.value("scale", 1.0);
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
                    std::to_string(L.prefiltered.base_size) + " (at most " + std::to_string(full) +
                    ")");
  } else {
    check_view_ref(L.prefiltered_view, L.prefiltered.texel_value_count() * 2,
                   lptr + "/prefiltered/bufferView", "prefiltered texels", diag);
  }
}

}  // namespace trillium::format::detail
