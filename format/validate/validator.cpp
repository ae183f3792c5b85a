#include "format/validate/validator.h"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "format/container/archive_parser.h"
#include "format/container/byte_source.h"

namespace trillium::validate {
namespace {

using format::Diagnostics;
using format::Finding;
using format::Severity;
using nlohmann::json;
namespace detail = format::detail;

std::string kind_name(format::ArchiveKind k) {
  return k == format::ArchiveKind::kLight ? "light" : "object";
}

void count(FileReport& r) {
  r.errors = r.warnings = r.infos = r.hints = 0;
  for (const Finding& f : r.findings) {
    switch (f.severity) {
      case Severity::kError:
        ++r.errors;
        break;
      case Severity::kWarning:
        ++r.warnings;
        break;
      case Severity::kInfo:
        ++r.infos;
        break;
      case Severity::kHint:
        ++r.hints;
        break;
    }
  }
}

// Stored and decoded bytes per part, from the parsed structure.
json part_sizes(const detail::ParsedArchive& p) {
  std::map<std::string, std::pair<uint64_t, uint64_t>> parts;
  std::vector<std::string> order;
  auto add = [&](int64_t view, const std::string& part) {
    if (view < 0 || static_cast<uint64_t>(view) >= p.views.size()) return;
    if (!parts.count(part)) order.push_back(part);
    parts[part].first += p.views[view].length;
    parts[part].second += p.views[view].decoded_length;
  };
  for (const auto& prim : p.primitives) add(prim.draco_view, "geometry");
  for (const auto& v : p.visibility) add(v.coverage, "coverage");
  for (const auto& w : p.weights) add(w.view, "weights");
  add(p.light.prefiltered_view, "prefiltered");
  for (const auto& s : p.sets) {
    const char* owner = s.layout.owner == format::SetOwner::kVisibility      ? "visibility"
                        : s.layout.owner == format::SetOwner::kLobe          ? "lobes"
                        : s.layout.owner == format::SetOwner::kRotationTable ? "table"
                                                                             : "unused";
    const std::string o(owner);
    add(s.roots, o + "/roots");
    add(s.root_scales, o + "/scales");
    add(s.scales, o + "/scales");
    for (size_t b = 0; b < s.bands.size(); ++b) {
      const std::string band = o + "/band" + std::to_string(b);
      add(s.bands[b].offsets, band + "/offsets");
      add(s.bands[b].nodes, band + "/nodes");
      add(s.bands[b].codes, band + "/codes");
    }
  }
  json out = json::array();
  out.push_back(
      {{"part", "json"}, {"storedBytes", p.glb.json_length}, {"decodedBytes", p.glb.json_length}});
  for (const std::string& name : order) {
    out.push_back(
        {{"part", name}, {"storedBytes", parts[name].first}, {"decodedBytes", parts[name].second}});
  }
  return out;
}

json summary(const detail::ParsedArchive& p) {
  json info = {{"kind", kind_name(p.kind)},
               {"version", std::to_string(p.version_major) + "." + std::to_string(p.version_minor)},
               {"fileBytes", p.glb.file_size}};
  info["basis"] = {{"level", p.basis.level},
                   {"orientation", p.basis.orientation},
                   {"numbering", p.basis.numbering},
                   {"wavelet", p.basis.wavelet},
                   {"areaChecksum", format::checksum_hex(p.basis.area_checksum)}};
  uint64_t vertices = 0, triangles = 0;
  for (const auto& prim : p.primitives) {
    const auto it = prim.attributes.find("POSITION");
    if (it != prim.attributes.end()) vertices += p.accessors[it->second].count;
    if (prim.indices >= 0) triangles += p.accessors[prim.indices].count / 3;
  }
  uint64_t items = 0, entries = 0;
  for (const auto& s : p.sets) {
    items += s.item_count;
    for (const auto& b : s.bands) entries += b.entry_count;
  }
  info["primitives"] = p.primitives.size();
  info["vertices"] = vertices;
  info["triangles"] = triangles;
  info["coefficientSets"] = p.sets.size();
  info["items"] = items;
  info["entries"] = entries;
  info["parts"] = part_sizes(p);
  return info;
}

// The BIN chunk's bytes outside every bufferView (alignment padding) must be zeros: no byte of
// an archive goes unchecked.
void check_padding(const detail::ArchiveParser& parser, Diagnostics& diag) {
  const detail::ParsedArchive& p = parser.parsed();
  if (!p.glb.has_bin) return;
  std::vector<std::pair<uint64_t, uint64_t>> spans;
  for (const auto& v : p.views) {
    if (v.usable) spans.push_back({v.offset, v.offset + v.length});
  }
  std::sort(spans.begin(), spans.end());
  uint64_t at = p.glb.bin_offset;
  const uint64_t end = p.glb.bin_offset + p.glb.bin_length;
  std::vector<uint8_t> gap;
  auto check_gap = [&](uint64_t from, uint64_t to) {
    if (to <= from) return;
    gap.resize(static_cast<size_t>(std::min<uint64_t>(to - from, 1u << 20)));
    for (uint64_t o = from; o < to; o += gap.size()) {
      const size_t n = static_cast<size_t>(std::min<uint64_t>(gap.size(), to - o));
      if (!parser.source().read(o, {gap.data(), n})) return;
      for (size_t i = 0; i < n; ++i) {
        if (gap[i] != 0) {
          diag.report("TRL_GLB_PADDING", "",
                      "a byte between bufferViews of the BIN chunk is not zero", o + i);
          return;
        }
      }
    }
  };
  for (const auto& [from, to] : spans) {
    check_gap(at, std::min(from, end));
    at = std::max(at, to);
  }
  check_gap(at, end);
}

FileReport run(std::shared_ptr<format::ByteSource> source, const std::string& name,
               const Options& options, size_t file_index) {
  FileReport r;
  r.path = name;
  format::ReadOptions ro;
  ro.verify_checksums = options.verify_checksums;
  ro.verify_draco_checksums = options.verify_draco_checksums;
  ro.budget = options.budget;
  detail::ArchiveParser parser(std::move(source), name, ro);
  Diagnostics diag(name, Diagnostics::Mode::kCollect, options.max_findings);
  parser.parse(diag);
  const detail::ParsedArchive& p = parser.parsed();
  const bool has_extension = p.version_major != 0;
  if (has_extension) {
    parser.check_all_data(diag, [&](size_t done, size_t total) {
      if (options.progress) options.progress(file_index, done, total);
    });
    // Checksums of bufferViews nothing refers to (the others were verified as they were read).
    // Their stored bytes only: decompressing them would decode bytes no reader uses and the
    // resource budget does not count (up to 4096x each).
    const std::vector<int64_t> used = detail::referenced_views(p);
    const std::set<int64_t> referenced(used.begin(), used.end());
    for (size_t v = 0; v < p.views.size(); ++v) {
      if (!referenced.count(static_cast<int64_t>(v)) && p.views[v].has_checksum) {
        parser.verify_view_checksum(static_cast<int64_t>(v),
                                    format::json_pointer("/bufferViews", v), diag);
      }
    }
    check_padding(parser, diag);
    r.kind = p.kind;
    r.basis = p.basis;
    r.info = summary(p);
  }
  r.findings = diag.findings();
  r.dropped = diag.dropped_count();
  if (options.strict) {
    for (Finding& f : r.findings) {
      if (f.severity == Severity::kWarning) f.severity = Severity::kError;
    }
  }
  count(r);
  return r;
}

json finding_json(const Finding& f) {
  json j = {{"code", f.code},
            {"severity", static_cast<int>(f.severity)},
            {"severityName", format::severity_name(f.severity)},
            {"message", f.message}};
  if (!f.pointer.empty()) j["pointer"] = f.pointer;
  if (f.offset) j["offset"] = *f.offset;
  return j;
}

}  // namespace

int Report::exit_status() const {
  bool invalid = compatibility_errors > 0;
  for (const FileReport& f : files) {
    if (!f.readable) return 2;
    invalid |= f.errors > 0;
  }
  return invalid ? 1 : 0;
}

FileReport validate_bytes(std::span<const uint8_t> bytes, const std::string& name,
                          const Options& options, size_t file_index) {
  return run(format::borrowed_source(bytes), name, options, file_index);
}

FileReport validate_file(const std::filesystem::path& path, const Options& options,
                         size_t file_index) {
  std::shared_ptr<format::ByteSource> source;
  try {
    source = format::open_file_source(path);
  } catch (const std::exception& e) {
    FileReport r;
    r.path = path.string();
    r.readable = false;
    r.findings.push_back({"TRL_IO_ERROR", Severity::kError, "", std::nullopt, e.what()});
    count(r);
    return r;
  }
  return run(std::move(source), path.string(), options, file_index);
}

void check_compatibility(Report& report) {
  std::vector<const FileReport*> objects, lights;
  for (const FileReport& f : report.files) {
    if (!f.kind || !f.basis) continue;
    (*f.kind == format::ArchiveKind::kLight ? lights : objects).push_back(&f);
  }
  if (report.files.size() > 1 && (objects.empty() || lights.empty())) {
    report.compatibility.push_back(
        {"TRL_COMPAT_PAIR", Severity::kInfo, "", std::nullopt,
         "no object and light archive among the files: nothing to check for compatibility"});
  }
  const std::string ptr = std::string("/extensions/") + format::kExtensionName + "/basis";
  for (const FileReport* o : objects) {
    for (const FileReport* l : lights) {
      const format::BasisId &a = *o->basis, &b = *l->basis;
      if (a == b) continue;
      std::string what;
      if (a.orientation == b.orientation && a.numbering == b.numbering && a.wavelet == b.wavelet &&
          a.level != b.level) {
        // The levels of one hierarchy nest (a level-l tree is the first levels of every finer
        // one), so a light table at another level is still usable: the paper's mode reads it at
        // levels up to its own, the wavelet-table mode needs it at the object's level or finer,
        // and the per-pixel lookup does not read the table at all. Each file's areaChecksum is
        // checked against this build's basis at its own level (TRL_BASIS_CHECKSUM).
        const std::string levels =
            "object level " + std::to_string(a.level) + ", light level " + std::to_string(b.level);
        report.compatibility.push_back(
            {"TRL_COMPAT_LEVELS", Severity::kInfo, ptr, std::nullopt,
             o->path + " and " + l->path + ": " + levels +
                 (b.level >= a.level
                      ? " (the light's table serves every mode)"
                      : " (the light's table serves the paper mode at levels <= " +
                            std::to_string(b.level) +
                            "; the wavelet-table mode needs a table at level >= " +
                            std::to_string(a.level) + "; the lookup mode reads no table)")});
        continue;
      }
      if (a.orientation != b.orientation || a.numbering != b.numbering || a.wavelet != b.wavelet) {
        what = "basis names (" + a.orientation + ", " + a.numbering + ", " + a.wavelet + ") vs (" +
               b.orientation + ", " + b.numbering + ", " + b.wavelet + ")";
      } else {
        what = "areaChecksum " + format::checksum_hex(a.area_checksum) + " vs " +
               format::checksum_hex(b.area_checksum);
      }
      report.compatibility.push_back(
          {"TRL_COMPAT_BASIS", Severity::kError, ptr, std::nullopt,
           o->path + " and " + l->path + " use different bases: " + what});
      ++report.compatibility_errors;
    }
  }
}

Report validate_files(const std::vector<std::filesystem::path>& paths, const Options& options) {
  Report report;
  for (size_t i = 0; i < paths.size(); ++i)
    report.files.push_back(validate_file(paths[i], options, i));
  check_compatibility(report);
  return report;
}

std::string report_text(const Report& report) {
  std::ostringstream out;
  for (const FileReport& f : report.files) {
    out << f.path << ": ";
    if (f.kind) {
      out << kind_name(*f.kind) << " archive, " << format::kExtensionName << " "
          << f.info.value("version", std::string("?")) << ", basis level " << f.basis->level;
      if (f.info.contains("primitives")) {
        out << ", " << f.info["primitives"].get<uint64_t>() << " primitives, "
            << f.info["coefficientSets"].get<uint64_t>() << " coefficient sets ("
            << f.info["entries"].get<uint64_t>() << " entries), "
            << f.info["fileBytes"].get<uint64_t>() << " bytes";
      }
    } else {
      out << (f.readable ? "not a readable archive" : "unreadable");
    }
    out << "\n";
    for (const Finding& x : f.findings) {
      out << "  " << format::severity_name(x.severity) << "  " << x.code;
      if (!x.pointer.empty()) out << "  " << x.pointer;
      if (x.offset) out << "  (byte " << *x.offset << ")";
      out << "\n      " << x.message << "\n";
    }
    if (f.dropped) out << "  ... and " << f.dropped << " more findings not listed\n";
    out << "  " << f.errors << " errors, " << f.warnings << " warnings, " << f.infos << " infos: "
        << (!f.readable ? "UNREADABLE"
            : f.errors  ? "INVALID"
                        : "VALID")
        << "\n";
  }
  for (const Finding& x : report.compatibility) {
    out << "together: " << format::severity_name(x.severity) << "  " << x.code << "\n      "
        << x.message << "\n";
  }
  return out.str();
}

json report_json(const Report& report) {
  json files = json::array();
  for (const FileReport& f : report.files) {
    json messages = json::array();
    for (const Finding& x : f.findings) messages.push_back(finding_json(x));
    files.push_back({{"uri", f.path},
                     {"readable", f.readable},
                     {"valid", f.readable && f.errors == 0},
                     {"issues",
                      {{"numErrors", f.errors},
                       {"numWarnings", f.warnings},
                       {"numInfos", f.infos},
                       {"numHints", f.hints},
                       {"messages", messages},
                       {"truncated", f.dropped > 0}}},
                     {"info", f.info}});
  }
  json compat = json::array();
  for (const Finding& x : report.compatibility) compat.push_back(finding_json(x));
  return {{"validator", "trillium-validate"},
          {"extension", format::kExtensionName},
          {"readerVersion",
           std::to_string(format::kFormatMajor) + "." + std::to_string(format::kFormatMinor)},
          {"files", files},
          {"compatibility", compat},
          {"exitStatus", report.exit_status()}};
}

}  // namespace trillium::validate
