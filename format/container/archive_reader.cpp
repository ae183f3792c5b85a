// The public reader: a parsed archive whose data is fetched, and checked, on demand.
#include <stdexcept>

#include "format/container/archive_io.h"
#include "format/container/archive_parser.h"

namespace trillium::format {

ArchiveReader::ArchiveReader(std::unique_ptr<detail::ArchiveParser> parser)
    : parser_(std::move(parser)) {}
ArchiveReader::~ArchiveReader() = default;
ArchiveReader::ArchiveReader(ArchiveReader&&) noexcept = default;
ArchiveReader& ArchiveReader::operator=(ArchiveReader&&) noexcept = default;

namespace {

Diagnostics throwing(const detail::ArchiveParser& p) {
  return Diagnostics(p.name(), Diagnostics::Mode::kThrow);
}

void expect_kind(const detail::ArchiveParser& p, ArchiveKind kind) {
  if (p.parsed().kind != kind) {
    Diagnostics d = throwing(p);
    d.report("TRL_KIND_MISMATCH", detail::kExtPointer + "/archive",
             std::string("this is ") +
                 (p.parsed().kind == ArchiveKind::kLight ? "a light" : "an object") + " archive, " +
                 (kind == ArchiveKind::kLight ? "a light" : "an object") + " archive was expected");
  }
}

// Load functions report through a throwing Diagnostics, so a false return without a throw means
// the structure already failed parse(), which also threw: never reached.
void must(bool ok, const char* what) {
  if (!ok)
    throw std::logic_error(std::string("archive ") + what + " unusable after a successful parse");
}

}  // namespace

ArchiveReader ArchiveReader::open(const std::filesystem::path& path, const ReadOptions& options) {
  std::shared_ptr<ByteSource> source;
  try {
    source = open_file_source(path);
  } catch (const std::runtime_error& e) {
    throw ArchiveError(path.string(),
                       Finding{"TRL_IO_ERROR", Severity::kError, "", std::nullopt, e.what()});
  }
  auto parser = std::make_unique<detail::ArchiveParser>(std::move(source), path.string(), options);
  Diagnostics d = throwing(*parser);
  parser->parse(d);
  return ArchiveReader(std::move(parser));
}

ArchiveReader ArchiveReader::from_bytes(std::vector<uint8_t> bytes, std::string name,
                                        const ReadOptions& options) {
  auto parser = std::make_unique<detail::ArchiveParser>(memory_source(std::move(bytes)),
                                                        std::move(name), options);
  Diagnostics d = throwing(*parser);
  parser->parse(d);
  return ArchiveReader(std::move(parser));
}

const std::string& ArchiveReader::name() const {
  return parser_->name();
}
ArchiveKind ArchiveReader::kind() const {
  return parser_->parsed().kind;
}
int ArchiveReader::version_major() const {
  return parser_->parsed().version_major;
}
int ArchiveReader::version_minor() const {
  return parser_->parsed().version_minor;
}
const BasisId& ArchiveReader::basis() const {
  return parser_->parsed().basis;
}
size_t ArchiveReader::set_count() const {
  return parser_->parsed().sets.size();
}
const SetLayout& ArchiveReader::set_layout(size_t set) const {
  return parser_->parsed().sets.at(set).layout;
}

int ArchiveReader::max_band_count() const {
  int n = 0;
  for (const auto& s : parser_->parsed().sets) n = std::max(n, static_cast<int>(s.bands.size()));
  return n;
}

CoefficientBand ArchiveReader::read_band(size_t set, int band) const {
  const auto& sets = parser_->parsed().sets;
  if (set >= sets.size() || band < 0 || static_cast<size_t>(band) >= sets[set].bands.size()) {
    throw std::out_of_range("band " + std::to_string(band) + " of set " + std::to_string(set) +
                            " does not exist in " + name());
  }
  Diagnostics d = throwing(*parser_);
  CoefficientBand out;
  must(parser_->load_band(set, static_cast<size_t>(band), &out, d), "band");
  return out;
}

ObjectArchive ArchiveReader::read_object(int bands) const {
  expect_kind(*parser_, ArchiveKind::kObject);
  const detail::ParsedArchive& p = parser_->parsed();
  Diagnostics d = throwing(*parser_);
  ObjectArchive a;
  a.version_major = p.version_major;
  a.version_minor = p.version_minor;
  a.basis = p.basis;
  a.bake_info = p.bake_info;
  for (size_t i = 0; i < p.primitives.size(); ++i) {
    Primitive prim;
    must(parser_->load_primitive(i, &prim, d), "primitive");
    a.primitives.push_back(std::move(prim));
  }
  for (size_t i = 0; i < p.visibility.size(); ++i) {
    VisibilityTexture v;
    must(parser_->load_visibility_coverage(i, &v, d), "coverage");
    must(parser_->load_set(static_cast<size_t>(p.visibility[i].set), bands, &v.coefficients, d),
         "set");
    a.visibility.push_back(std::move(v));
  }
  for (const detail::LobeInfo& info : p.lobes) {
    BrdfLobe lobe = info.lobe;
    must(parser_->load_set(static_cast<size_t>(info.set), bands, &lobe.slices, d), "set");
    a.lobes.push_back(std::move(lobe));
  }
  for (const detail::MaterialInfo& m : p.materials) a.materials.push_back(m.material);
  for (size_t i = 0; i < p.weights.size(); ++i) {
    WeightTexture w;
    must(parser_->load_weights(i, &w, d), "weights");
    a.weights.push_back(std::move(w));
  }
  return a;
}

LightArchive ArchiveReader::read_light(int bands) const {
  expect_kind(*parser_, ArchiveKind::kLight);
  const detail::ParsedArchive& p = parser_->parsed();
  Diagnostics d = throwing(*parser_);
  LightArchive a;
  a.version_major = p.version_major;
  a.version_minor = p.version_minor;
  a.basis = p.basis;
  a.bake_info = p.bake_info;
  a.intensity = p.light.intensity;
  a.rotation_deg = p.light.rotation_deg;
  if (p.light.has_table) {
    RotationTable t = p.light.table;
    must(parser_->load_set(static_cast<size_t>(p.light.table_set), bands, &t.coefficients, d),
         "set");
    a.table = std::move(t);
  }
  if (p.light.has_prefiltered) {
    PrefilteredEnvironment e;
    must(parser_->load_prefiltered(&e, d), "environment");
    a.prefiltered = std::move(e);
  }
  return a;
}

ObjectArchive read_object_archive(const std::filesystem::path& path) {
  return ArchiveReader::open(path).read_object(-1);
}

LightArchive read_light_archive(const std::filesystem::path& path) {
  return ArchiveReader::open(path).read_light(-1);
}

}  // namespace trillium::format
