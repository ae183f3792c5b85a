// The engine behind ArchiveReader and trillium-validate: every check of an archive, written once.
//
// parse() checks the structure: the GLB container, the glTF JSON the archive relies on (buffers,
// bufferViews, accessors, meshes, materials, nodes, scenes), the extension's version, its JSON
// Schema (format/spec/schema/) and its cross-references and sizes. It reads the JSON chunk and
// nothing of the BIN chunk but its padding. The load_* functions then fetch data on demand, each
// checked as it is fetched: bounds, checksum, decompression, counts, ordering, finite values.
//
// Every check reports to a Diagnostics: in throwing mode (the reader) the first error throws
// ArchiveError; in collecting mode (the validator) the functions report everything they find
// and return false when the data they were asked for is unusable. The load functions take their
// own Diagnostics, so one parsed archive can serve many threads.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "format/container/archive.h"
#include "format/container/archive_io.h"
#include "format/container/buffer_codec.h"
#include "format/container/byte_source.h"
#include "format/container/diagnostics.h"
#include "format/container/glb.h"
#include "format/container/json_schema.h"

namespace trillium::format::detail {

inline const std::string kExtPointer = std::string("/extensions/") + kExtensionName;

struct BufferViewInfo {
  bool usable = false;  // in bounds (so its bytes can be read)
  uint64_t offset = 0;  // absolute file offset of the stored bytes
  uint64_t length = 0;  // stored bytes
  uint32_t stride = 0;
  bool has_checksum = false;
  uint64_t checksum = 0;
  Compression compression = Compression::kNone;
  Filter filter = Filter::kNone;
  uint32_t element_size = 1;
  uint64_t decoded_length = 0;  // == length when not compressed
};

struct AccessorInfo {
  bool usable = false;
  int64_t buffer_view = -1;
  uint32_t component_type = 0;
  int components = 0;
  std::string type;
  uint64_t count = 0;
  std::vector<double> min, max;
};

struct PrimitiveInfo {
  std::string pointer;  // /meshes/m/primitives/p
  std::string name;     // the mesh's
  std::map<std::string, int64_t> attributes;
  int64_t indices = -1;
  int64_t material = -1;
  int64_t draco_view = -1;
  std::map<std::string, int> draco_attributes;
  int atlas_texcoord = 1;
  int64_t visibility = -1;
  bool usable = false;  // everything above is consistent
};

struct MaterialInfo {
  Material material;  // fallback factors and the extension's lobes and weights
};

struct BandInfo {
  std::string pointer;
  int depth_begin = 0, depth_end = 0;
  uint64_t entry_count = 0;
  int64_t offsets = -1, nodes = -1, codes = -1;
};

struct SetInfo {
  std::string pointer;
  int level = 0;
  uint32_t item_count = 0;
  bool dense = false;
  Encoding encoding = Encoding::kSnorm16;
  int64_t roots = -1, root_scales = -1, scales = -1;
  std::vector<BandInfo> bands;
  bool usable = false;
  SetLayout layout;
};

struct VisibilityInfo {
  std::string pointer;
  uint32_t width = 0, height = 0;
  int64_t coverage = -1;
  int64_t set = -1;
};

struct LobeInfo {
  std::string pointer;
  BrdfLobe lobe;  // slices left empty
  int64_t set = -1;
};

struct WeightInfo {
  std::string pointer;
  uint32_t width = 0, height = 0, lobe_count = 0;
  WeightCoordinates coordinates = WeightCoordinates::kAtlas;
  int64_t view = -1;
};

struct LightInfo {
  double intensity = 1.0, rotation_deg = 0.0;
  bool has_table = false;
  RotationTable table;  // coefficients left empty
  int64_t table_set = -1;
  bool has_prefiltered = false;
  PrefilteredEnvironment prefiltered;  // texels left empty
  int64_t prefiltered_view = -1;
};

struct ParsedArchive {
  GlbLayout glb;
  nlohmann::json json;
  ArchiveKind kind = ArchiveKind::kObject;
  int version_major = 0, version_minor = 0;
  BasisId basis;
  bool basis_known = false;  // names and checksum match this build
  std::vector<BufferViewInfo> views;
  std::vector<AccessorInfo> accessors;
  std::vector<PrimitiveInfo> primitives;
  std::vector<MaterialInfo> materials;
  std::vector<SetInfo> sets;
  std::vector<VisibilityInfo> visibility;
  std::vector<LobeInfo> lobes;
  std::vector<WeightInfo> weights;
  LightInfo light;
  nlohmann::json bake_info = nlohmann::json::object();
};

class ArchiveParser {
 public:
  ArchiveParser(std::shared_ptr<ByteSource> source, std::string name, ReadOptions options);

  // Structure checks; true when the archive can be read (no error was found).
  bool parse(Diagnostics& diag);
  const ParsedArchive& parsed() const { return p_; }
  const std::string& name() const { return name_; }
  const ByteSource& source() const { return *source_; }
  const ReadOptions& options() const { return options_; }

  // A bufferView's decoded bytes (checked: bounds, checksum, decompression, and its decoded
  // length against `expected` when given). `pointer` names the property that refers to it.
  std::optional<std::vector<uint8_t>> view_bytes(int64_t view, const std::string& pointer,
                                                 std::optional<uint64_t> expected,
                                                 Diagnostics& diag,
                                                 bool always_verify = false) const;

  // Only the checksum of a view's stored bytes (nothing is decompressed): for views nothing
  // refers to, whose decoded bytes no reader uses and no budget counts.
  bool verify_view_checksum(int64_t view, const std::string& pointer, Diagnostics& diag) const;

  bool load_primitive(size_t index, Primitive* out, Diagnostics& diag) const;
  bool load_visibility_coverage(size_t index, VisibilityTexture* out, Diagnostics& diag) const;
  bool load_weights(size_t index, WeightTexture* out, Diagnostics& diag) const;
  bool load_prefiltered(PrefilteredEnvironment* out, Diagnostics& diag) const;
  // A set's roots and scales (bands left empty, depth ranges not filled).
  bool load_set_head(size_t set, CoefficientSet* out, Diagnostics& diag) const;
  bool load_band(size_t set, size_t band, CoefficientBand* out, Diagnostics& diag) const;
  // A set with its first `bands` bands (all for < 0).
  bool load_set(size_t set, int bands, CoefficientSet* out, Diagnostics& diag) const;

  // Loads and checks everything (the validator's deep pass, and the writer's verification);
  // progress(done, total) is called after each piece when given. Nothing is loaded from an
  // archive beyond the resource budget (already reported by parse()).
  void check_all_data(Diagnostics& diag,
                      const std::function<void(size_t, size_t)>& progress = {}) const;

 private:
  // The glTF core (archive_parser_gltf.cpp): asset, extension lists, buffers, bufferViews,
  // accessors, materials, meshes and their Draco payloads, nodes and scenes.
  bool parse_core(Diagnostics& diag);
  void parse_asset(Diagnostics& diag);
  void parse_extension_lists(Diagnostics& diag);
  void parse_buffers(Diagnostics& diag);
  void parse_buffer_views(Diagnostics& diag);
  void parse_accessors(Diagnostics& diag);
  void parse_materials(Diagnostics& diag);
  void parse_meshes(Diagnostics& diag);
  PrimitiveInfo parse_primitive(const nlohmann::json& prim, std::string pointer, std::string name,
                                Diagnostics& diag) const;
  bool parse_primitive_attributes(const nlohmann::json& prim, PrimitiveInfo& info,
                                  Diagnostics& diag) const;
  bool check_primitive_mode(const nlohmann::json& prim, const PrimitiveInfo& info,
                            Diagnostics& diag) const;
  bool parse_draco_extension(const nlohmann::json* draco, PrimitiveInfo& info,
                             Diagnostics& diag) const;
  // The attributes the archive needs, their formats and counts; then POSITION's bounds and the
  // indices.
  bool check_primitive_attributes(const PrimitiveInfo& info, bool has_draco,
                                  Diagnostics& diag) const;
  bool check_position_bounds(const PrimitiveInfo& info, Diagnostics& diag) const;
  bool check_indices_accessor(const PrimitiveInfo& info, Diagnostics& diag) const;
  void parse_nodes(Diagnostics& diag);

  // The extension (archive_parser_extension.cpp): the root object's version, schema, basis and
  // coefficient sets, and the extension objects on bufferViews, materials and primitives.
  bool parse_extension(Diagnostics& diag);
  bool parse_extension_version(const nlohmann::json& ext, Diagnostics& diag);
  bool parse_basis(const nlohmann::json& ext, Diagnostics& diag);
  bool parse_sets(const nlohmann::json& ext, Diagnostics& diag);
  void parse_buffer_view_extension(const nlohmann::json& ext, const std::string& eptr,
                                   BufferViewInfo& info, Diagnostics& diag) const;
  void parse_material_extension(const nlohmann::json& ext, const std::string& eptr, Material& out,
                                Diagnostics& diag) const;
  bool parse_primitive_extension(const nlohmann::json& prim, PrimitiveInfo& info,
                                 Diagnostics& diag) const;

  // The extension's arrays that own coefficient sets (archive_parser_owners.cpp), each claiming
  // its set as it is read.
  void parse_visibility(const nlohmann::json& ext, Diagnostics& diag);
  void parse_lobes(const nlohmann::json& ext, Diagnostics& diag);
  void parse_weight_textures(const nlohmann::json& ext, Diagnostics& diag);
  void parse_lighting(const nlohmann::json& ext, Diagnostics& diag);
  void parse_rotation_table(const nlohmann::json& table, const std::string& lptr,
                            Diagnostics& diag);
  void parse_prefiltered(const nlohmann::json& prefiltered, const std::string& lptr,
                         Diagnostics& diag);
  // Records `owner` as the one user of coefficient set `set`; false (reported) for a set that
  // does not exist or already has an owner.
  bool claim_set(int64_t set, const std::string& pointer, SetOwner owner, size_t index,
                 Diagnostics& diag);

  // Cross-references and sizes (archive_parser_cross_check.cpp), once everything is parsed.
  void cross_check(Diagnostics& diag);
  void check_set_sizes(SetInfo& s, Diagnostics& diag) const;
  bool check_band_sizes(const SetInfo& s, const BandInfo& b, Diagnostics& diag) const;
  void fill_set_layout(SetInfo& s) const;
  void check_draco_checksums(Diagnostics& diag) const;
  void check_kind_contents(const nlohmann::json& ext, Diagnostics& diag) const;
  void check_unused_sets(Diagnostics& diag) const;
  void check_material_references(size_t m, Diagnostics& diag) const;
  void check_primitive_references(PrimitiveInfo& prim, Diagnostics& diag) const;
  // The archive-wide resource budget (options_.budget): decoded bytes over every reference,
  // decompressions and atlas texels, checked before anything is decoded
  // (archive_parser_budget.cpp).
  void check_budget(Diagnostics& diag);
  // Checks a reference to a bufferView holding `expected` decoded bytes (0: the reference must
  // be absent). True when the view can be loaded.
  bool check_view_ref(int64_t view, uint64_t expected, const std::string& pointer, const char* what,
                      Diagnostics& diag) const;

  std::shared_ptr<ByteSource> source_;
  std::string name_;
  ReadOptions options_;
  ParsedArchive p_;
  // Parse state shared by the steps.
  std::set<std::string> used_;
  bool draco_required_ = false;
  bool buffer_ok_ = false;
  bool over_budget_ = false;  // check_budget() found the archive beyond the resource budget
  uint64_t buffer_length_ = 0;
  SchemaCheckOptions schema_options_;
  std::vector<int> set_references_;  // owners of each coefficient set (claim_set())
};

// Which buffer views the extension and Draco read (for TRL_CHECKSUM_MISSING and alignment).
std::vector<int64_t> referenced_views(const ParsedArchive& p);

}  // namespace trillium::format::detail
