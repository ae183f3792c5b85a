// The archive-wide resource budget (ReadOptions::budget): what reading the archive would decode,
// decompress and keep of atlas texels, counted from the parsed structure before any data is read.
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "format/container/archive_parser.h"
#include "format/container/archive_parser_json.h"

namespace trillium::format::detail {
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

}  // namespace trillium::format::detail
