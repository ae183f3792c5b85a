#include "format/container/diagnostics.h"

#include <algorithm>
#include <array>

namespace trillium::format {
namespace {

using S = Severity;

// Sorted by code (checked by a test); the summaries are the README's table.
constexpr std::array kCodes = {
    CodeInfo{"TRL_BASIS_CHECKSUM", S::kError,
             "basis areaChecksum differs from this build's basis at that level"},
    CodeInfo{"TRL_BASIS_UNKNOWN", S::kError,
             "basis orientation, numbering or wavelet names a basis this build does not have"},
    CodeInfo{"TRL_BUFFER_VIEW_BOUNDS", S::kError,
             "bufferView lies outside its buffer or the BIN chunk"},
    CodeInfo{"TRL_BUFFER_VIEW_STRIDE", S::kError,
             "bufferView byteStride outside 4..252 or not a multiple of 4"},
    CodeInfo{"TRL_BUFFER_VIEW_UNALIGNED", S::kWarning,
             "a bufferView the extension reads does not start on an 8-byte boundary"},
    CodeInfo{"TRL_CHECKSUM_MISMATCH", S::kError,
             "bufferView bytes do not match their XXH3-64 checksum"},
    CodeInfo{"TRL_CHECKSUM_MISSING", S::kError, "a bufferView the archive reads has no checksum"},
    CodeInfo{"TRL_COMPAT_BASIS", S::kError,
             "object and light archives name different bases (level, names or checksum)"},
    CodeInfo{"TRL_COMPAT_LEVELS", S::kInfo,
             "object and light archives use different levels of the same basis (which modes the "
             "light's table serves)"},
    CodeInfo{"TRL_COMPAT_PAIR", S::kInfo,
             "files given together are not one object and one light archive"},
    CodeInfo{"TRL_COMPRESSION_INVALID", S::kError,
             "a compressed bufferView does not decompress to its decodedByteLength"},
    CodeInfo{"TRL_COMPRESSION_RATIO", S::kError,
             "a compressed bufferView declares more than the allowed decoded size"},
    CodeInfo{"TRL_COUNT_MISMATCH", S::kError,
             "a count disagrees with the data it describes (items, slices, samples, texels)"},
    CodeInfo{"TRL_DATA_COVERAGE_PADDING", S::kWarning,
             "coverage bits beyond width x height are set"},
    CodeInfo{"TRL_DATA_LOBE_ALBEDO", S::kError,
             "a lobe's albedo is on a constant lobe or not finite float32 values >= 0"},
    CodeInfo{"TRL_DATA_NEGATIVE_WEIGHT", S::kError,
             "a weight texture holds a negative lobe weight"},
    CodeInfo{"TRL_DATA_NODE_DEPTH", S::kError, "a wavelet node lies outside its band's depths"},
    CodeInfo{"TRL_DATA_NODE_ORDER", S::kError,
             "wavelet nodes of an item are not strictly increasing"},
    CodeInfo{"TRL_DATA_NODE_RANGE", S::kError, "a wavelet node id is beyond the basis level"},
    CodeInfo{"TRL_DATA_NON_FINITE", S::kError, "a stored value is NaN or infinite"},
    CodeInfo{"TRL_DATA_OFFSETS", S::kError,
             "band offsets do not start at 0, decrease, or do not end at entryCount"},
    CodeInfo{"TRL_DATA_PREFILTERED_SCALE", S::kError,
             "the prefiltered environment's scale is not a finite positive float32"},
    CodeInfo{"TRL_DATA_SCALE", S::kError, "a snorm scale is not finite and positive"},
    CodeInfo{"TRL_DATA_SNORM_MIN", S::kWarning,
             "a snorm code holds the most negative value, which decodes as -1 like its neighbour"},
    CodeInfo{"TRL_DRACO_ATTRIBUTE", S::kError,
             "a Draco attribute is missing or has the wrong number of components"},
    CodeInfo{"TRL_DRACO_BOUNDS", S::kError, "accessor min/max differ from the decoded Draco data"},
    CodeInfo{"TRL_DRACO_COUNT_MISMATCH", S::kError,
             "decoded Draco counts differ from the accessors' counts"},
    CodeInfo{"TRL_DRACO_DECODE", S::kError, "the Draco decoder rejected the payload"},
    CodeInfo{"TRL_DRACO_MISSING", S::kError,
             "a mesh primitive has no KHR_draco_mesh_compression payload"},
    CodeInfo{"TRL_EXTENSION_MISSING", S::kError,
             "the glTF has no TRILLIUM_prt_relighting root extension: not a Trillium archive"},
    CodeInfo{"TRL_EXTENSION_REQUIRED", S::kWarning,
             "TRILLIUM_prt_relighting is listed in extensionsRequired"},
    CodeInfo{"TRL_EXTENSION_UNDECLARED", S::kError,
             "an extension is used but not listed in extensionsUsed"},
    CodeInfo{"TRL_EXTENSION_UNSUPPORTED", S::kError,
             "a required extension is not one this reader supports"},
    CodeInfo{"TRL_GLB_CHUNK_OVERFLOW", S::kError, "a chunk's length runs past the end of the file"},
    CodeInfo{"TRL_GLB_CHUNK_UNALIGNED", S::kError, "a chunk's length is not a multiple of 4"},
    CodeInfo{"TRL_GLB_EMPTY_CHUNK", S::kError, "a chunk has zero length"},
    CodeInfo{"TRL_GLB_LENGTH_MISMATCH", S::kError,
             "the GLB header's length differs from the file's size"},
    CodeInfo{"TRL_GLB_MAGIC", S::kError, "the file does not start with the GLB magic 'glTF'"},
    CodeInfo{"TRL_GLB_MISALIGNED_BIN", S::kWarning,
             "the BIN chunk's data does not start on an 8-byte file offset"},
    CodeInfo{"TRL_GLB_PADDING", S::kWarning,
             "BIN chunk padding (after the buffer or between bufferViews) is not zeros"},
    CodeInfo{"TRL_GLB_TRUNCATED", S::kError,
             "the file ends inside the GLB header or a chunk header"},
    CodeInfo{"TRL_GLB_UNEXPECTED_CHUNK", S::kError,
             "the first chunk is not JSON, or a JSON or BIN chunk appears again"},
    CodeInfo{"TRL_GLB_UNKNOWN_CHUNK", S::kWarning, "a chunk of unknown type (ignored)"},
    CodeInfo{"TRL_GLB_VERSION", S::kError, "the GLB container version is not 2"},
    CodeInfo{"TRL_GLTF_ACCESSOR", S::kError,
             "an accessor's type, componentType, count, min/max or bounds are invalid"},
    CodeInfo{"TRL_GLTF_ASSET", S::kError, "asset.version is not a glTF 2.x version"},
    CodeInfo{"TRL_GLTF_BUFFER", S::kError,
             "buffer 0 is not the GLB BIN chunk or its byteLength does not match it"},
    CodeInfo{"TRL_GLTF_INDEX", S::kError, "an index refers to no object of its array"},
    CodeInfo{"TRL_GLTF_NODE_TRANSFORM", S::kWarning,
             "a node with a mesh has a transform; archive geometry is in world space"},
    CodeInfo{"TRL_GLTF_PRIMITIVE", S::kError,
             "a mesh primitive is not indexed triangles with the attributes the archive needs"},
    CodeInfo{"TRL_IO_ERROR", S::kError, "the file cannot be read"},
    CodeInfo{"TRL_JSON_INVALID", S::kError,
             "the JSON chunk is not valid UTF-8 JSON (or starts with a byte-order mark)"},
    CodeInfo{"TRL_JSON_TOO_DEEP", S::kError, "JSON nesting is deeper than the documented cap"},
    CodeInfo{"TRL_JSON_TOO_LARGE", S::kError, "the JSON chunk is larger than the documented cap"},
    CodeInfo{"TRL_JSON_TYPE", S::kError,
             "a glTF property has the wrong type, is missing, or is out of range"},
    CodeInfo{"TRL_KIND_MISMATCH", S::kError,
             "the archive is not of the kind asked for (object or light)"},
    CodeInfo{"TRL_LIMIT", S::kError, "a count is beyond a documented cap"},
    CodeInfo{"TRL_LIMIT_ATLAS_TEXELS", S::kError,
             "the visibility textures' texels, summed, exceed the resource budget"},
    CodeInfo{"TRL_LIMIT_DECODED_BYTES", S::kError,
             "the decoded bytes of every bufferView reference, summed, exceed the resource budget"},
    CodeInfo{"TRL_LIMIT_DECOMPRESSIONS", S::kError,
             "references to compressed bufferViews exceed the resource budget's decompressions"},
    CodeInfo{"TRL_LIMIT_GPU_BYTES", S::kError,
             "the GPU bytes a resident scene plans exceed the resource budget (runtime)"},
    CodeInfo{"TRL_LIMIT_HOST_BYTES", S::kError,
             "the host bytes a resident scene plans exceed the resource budget (runtime)"},
    CodeInfo{"TRL_LIMIT_WORD_OFFSET", S::kError,
             "a resident scene's packed arrays outgrow their 32-bit word offsets (runtime)"},
    CodeInfo{"TRL_REFERENCE", S::kError, "an extension index refers to no object of its array"},
    CodeInfo{"TRL_SCHEMA_ARRAY_LENGTH", S::kError,
             "an array has fewer or more items than its schema allows"},
    CodeInfo{"TRL_SCHEMA_MISMATCH", S::kError,
             "a value fails a schema combination (oneOf, anyOf, not, if/then)"},
    CodeInfo{"TRL_SCHEMA_PATTERN", S::kError, "a string does not match its schema pattern"},
    CodeInfo{"TRL_SCHEMA_REQUIRED", S::kError, "a required property is missing"},
    CodeInfo{"TRL_SCHEMA_STRING_LENGTH", S::kError,
             "a string is shorter or longer than its schema allows"},
    CodeInfo{"TRL_SCHEMA_TYPE", S::kError, "a value has the wrong JSON type"},
    CodeInfo{"TRL_SCHEMA_VALUE", S::kError, "a value is not one of the allowed values"},
    CodeInfo{"TRL_SCHEMA_VALUE_RANGE", S::kError, "a number is outside its schema range"},
    CodeInfo{"TRL_SET_SHARED", S::kError, "a coefficient set is referenced more than once"},
    CodeInfo{"TRL_SET_UNUSED", S::kWarning, "a coefficient set is referenced by nothing"},
    CodeInfo{"TRL_STRUCTURE", S::kError,
             "the extension's structure is inconsistent (bands, layouts, sizes)"},
    CodeInfo{"TRL_UNEXPECTED_PROPERTY", S::kWarning,
             "a property the schema does not define (ignored; info when from a newer minor)"},
    CodeInfo{"TRL_VERSION_INVALID", S::kError,
             "the extension version is not of the form MAJOR.MINOR"},
    CodeInfo{"TRL_VERSION_NEWER_MINOR", S::kInfo,
             "the archive has a newer minor version; properties this reader does not know are "
             "ignored"},
    CodeInfo{"TRL_VERSION_UNSUPPORTED", S::kError,
             "the archive's major version is not one this reader supports"},
    CodeInfo{"TRL_VIEW_SIZE", S::kError,
             "a bufferView's decoded length differs from the size its description implies"},
};

}  // namespace

std::string_view severity_name(Severity s) {
  switch (s) {
    case Severity::kError:
      return "error";
    case Severity::kWarning:
      return "warning";
    case Severity::kInfo:
      return "info";
    case Severity::kHint:
      return "hint";
  }
  return "error";
}

std::span<const CodeInfo> all_codes() {
  return kCodes;
}

const CodeInfo& code_info(std::string_view code) {
  const auto it =
      std::lower_bound(kCodes.begin(), kCodes.end(), code,
                       [](const CodeInfo& c, std::string_view k) { return c.code < k; });
  if (it == kCodes.end() || it->code != code) {
    throw std::logic_error("unknown diagnostic code " + std::string(code));
  }
  return *it;
}

std::string format_finding(std::string_view file, const Finding& f) {
  std::string s(file);
  s += ": ";
  if (!f.pointer.empty()) {
    s += f.pointer;
    s += f.offset ? " " : ": ";
  }
  if (f.offset) {
    s += "(byte " + std::to_string(*f.offset) + "): ";
  }
  s += f.message;
  s += " [";
  s += f.code;
  s += "]";
  return s;
}

ArchiveError::ArchiveError(std::string file, Finding finding)
    : std::runtime_error(format_finding(file, finding)),
      file_(std::move(file)),
      finding_(std::move(finding)) {}

Diagnostics::Diagnostics(std::string file, Mode mode, size_t max_findings)
    : file_(std::move(file)), mode_(mode), max_findings_(max_findings) {}

void Diagnostics::report(std::string_view code, std::string pointer, std::string message,
                         std::optional<uint64_t> offset) {
  report(code, code_info(code).severity, std::move(pointer), std::move(message), offset);
}

void Diagnostics::report(std::string_view code, Severity severity, std::string pointer,
                         std::string message, std::optional<uint64_t> offset) {
  (void)code_info(code);  // unknown codes are programming errors in every mode
  Finding f{std::string(code), severity, std::move(pointer), offset, std::move(message)};
  if (severity == Severity::kError) {
    ++errors_;
    if (mode_ == Mode::kThrow) throw ArchiveError(file_, std::move(f));
  }
  if (findings_.size() < max_findings_) {
    findings_.push_back(std::move(f));
  } else {
    ++dropped_;
  }
}

std::string json_pointer(std::string_view base, std::string_view token) {
  std::string s(base);
  s += '/';
  for (char c : token) {
    if (c == '~') {
      s += "~0";
    } else if (c == '/') {
      s += "~1";
    } else {
      s += c;
    }
  }
  return s;
}

std::string json_pointer(std::string_view base, uint64_t index) {
  return std::string(base) + "/" + std::to_string(index);
}

}  // namespace trillium::format
