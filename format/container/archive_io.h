// Reading and writing archives (format/spec/README.md is the file format).
//
// Writing is deterministic (same archive and options, same bytes, on any machine with the same
// libdraco and libzstd) and atomic (AtomicFile: the file appears complete or not at all). Before
// the file is committed the writer reads its own output back with every check the reader and the
// validator apply (WriteOptions::verify), so an inconsistent archive in memory is refused with
// std::invalid_argument naming the first problem, instead of being written.
//
// Reading is streaming: ArchiveReader::open() reads and checks the GLB header, the JSON chunk and
// the extension's structure only; geometry, textures and coefficient bands are fetched on demand
// (positional reads, thread-safe), each checked (checksum, bounds, counts, ordering, finite
// values) when it is fetched. A renderer can so upload coarse to fine:
//
//   ArchiveReader r = ArchiveReader::open("bunny.glb");
//   ObjectArchive a = r.read_object(0);             // everything but the wavelet bands
//   for (int b = 0; b < r.max_band_count(); ++b)
//     for (size_t s = 0; s < r.set_count(); ++s)
//       if (b < r.set_layout(s).band_count()) upload(s, r.read_band(s, b));
//
// Input errors throw ArchiveError (diagnostics.h): the file, the place (JSON pointer and/or byte
// offset), what was expected, and a stable code shared with trillium-validate.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "format/container/archive.h"
#include "format/container/diagnostics.h"
#include "format/container/draco_codec.h"
#include "format/container/limits.h"

namespace trillium::format {

struct WriteOptions {
  DracoSettings draco;
  // The lossless stage: each bufferView is stored zstd-compressed (with a byte-shuffle filter
  // where its elements are wider than a byte) when that saves at least min_saving of its bytes.
  bool lossless = true;
  int zstd_level = 6;  // 6: within 0.5 % of level 9 at half its time (measured)
  double min_saving = 0.02;
  // Read the written bytes back with every reader and validator check before committing.
  bool verify = true;
};

// Bytes of one part of an archive: raw = as the data model holds it (decoded bufferViews, and for
// geometry the uncompressed float32 attributes and uint32 indices); stored = in the file.
struct PartSize {
  std::string part;  // "geometry", "coverage", "visibility/band1/nodes", "json", ...
  uint64_t raw_bytes = 0;
  uint64_t stored_bytes = 0;
  uint64_t views = 0;
};
struct ArchiveStats {
  uint64_t file_bytes = 0;
  std::vector<PartSize> parts;  // in file order of first appearance
};

// Writes atomically; throws std::invalid_argument for an inconsistent archive and
// std::runtime_error for I/O errors (both naming the path).
ArchiveStats write_object_archive(const std::filesystem::path& path, const ObjectArchive& archive,
                                  const WriteOptions& options = {});
ArchiveStats write_light_archive(const std::filesystem::path& path, const LightArchive& archive,
                                 const WriteOptions& options = {});
// The same bytes, in memory.
std::vector<uint8_t> object_archive_bytes(const ObjectArchive& archive,
                                          const WriteOptions& options = {},
                                          ArchiveStats* stats = nullptr);
std::vector<uint8_t> light_archive_bytes(const LightArchive& archive,
                                         const WriteOptions& options = {},
                                         ArchiveStats* stats = nullptr);

enum class ArchiveKind : uint8_t { kObject, kLight };

struct ReadOptions {
  // Verify every bufferView's checksum before using its bytes (the fuzzer turns this off to
  // reach the decoders behind it).
  bool verify_checksums = true;
  // Verify the checksums of Draco payloads even when verify_checksums is off. libdraco 1.5.5
  // (Debian 12) spends seconds and hundreds of MB on some corrupt payloads before it rejects
  // them (an unbounded count in its texture-coordinate predictor), so the fuzzer keeps this on
  // to spend its time in Trillium's code; see format/spec/README.md, "Security".
  bool verify_draco_checksums = true;
  // What reading the archive may cost in total (limits.h), checked before decoding.
  ResourceBudget budget;
};

// Where a coefficient set belongs (kNone: referenced by nothing, which the validator warns of).
enum class SetOwner : uint8_t { kNone, kVisibility, kLobe, kRotationTable };

struct SetLayout {
  SetOwner owner = SetOwner::kNone;
  size_t owner_index = 0;  // visibility texture or lobe index (0 for the rotation table)
  int level = 0;
  uint32_t item_count = 0;
  bool dense = false;
  Encoding encoding = Encoding::kSnorm16;
  struct Band {
    int depth_begin = 0, depth_end = 0;
    uint64_t entry_count = 0;
    uint64_t stored_bytes = 0;  // offsets + nodes + codes as stored in the file
  };
  std::vector<Band> bands;
  int band_count() const { return static_cast<int>(bands.size()); }
};

namespace detail {
class ArchiveParser;
}

class ArchiveReader {
 public:
  static ArchiveReader open(const std::filesystem::path& path, const ReadOptions& options = {});
  static ArchiveReader from_bytes(std::vector<uint8_t> bytes, std::string name = "<memory>",
                                  const ReadOptions& options = {});
  ~ArchiveReader();
  ArchiveReader(ArchiveReader&&) noexcept;
  ArchiveReader& operator=(ArchiveReader&&) noexcept;

  const std::string& name() const;
  ArchiveKind kind() const;
  int version_major() const;
  int version_minor() const;
  const BasisId& basis() const;

  // Everything of an object (light) archive, with every coefficient set holding its roots and
  // scales and its first `bands` bands (all of them for bands < 0). Throws ArchiveError with
  // TRL_KIND_MISMATCH for the other kind.
  ObjectArchive read_object(int bands = -1) const;
  LightArchive read_light(int bands = -1) const;

  // Coefficient sets in file order (the extension's coefficientSets).
  size_t set_count() const;
  const SetLayout& set_layout(size_t set) const;
  int max_band_count() const;
  // One band of one set, checked.
  CoefficientBand read_band(size_t set, int band) const;

 private:
  explicit ArchiveReader(std::unique_ptr<detail::ArchiveParser> parser);
  std::unique_ptr<detail::ArchiveParser> parser_;
};

// Whole archives (every band), and the archive kind of a file.
ObjectArchive read_object_archive(const std::filesystem::path& path);
LightArchive read_light_archive(const std::filesystem::path& path);

}  // namespace trillium::format
