// How a bufferView's bytes are stored: the checksum, and the optional lossless stage.
//
//   stored bytes  = compress(filter(decoded bytes))   (or the decoded bytes themselves)
//   checksum      = XXH3-64 (seed 0) of the stored bytes, as 16 lowercase hex digits
//
// Filters: "byteShuffle" with element size k regroups an array of k-byte elements into k planes
// (all first bytes, then all second bytes, ...), which lets the compressor see the slowly varying
// high bytes of quantized coefficients as runs. Compression: "zstd" (one Zstandard frame with its
// content size and content checksum). The writer keeps a stored form only when it saves at least
// WriteOptions::min_saving of the view (format/spec/README.md, "Lossless stage").
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace trillium::format {

uint64_t checksum_xxh3(std::span<const uint8_t> bytes);
std::string checksum_hex(uint64_t checksum);
// Parses exactly 16 lowercase hex digits.
bool parse_checksum_hex(std::string_view s, uint64_t* out);

enum class Compression : uint8_t { kNone, kZstd };
enum class Filter : uint8_t { kNone, kByteShuffle };
std::string_view compression_name(Compression c);  // "none", "zstd"
std::string_view filter_name(Filter f);            // "none", "byteShuffle"
bool parse_compression(std::string_view s, Compression* out);
bool parse_filter(std::string_view s, Filter* out);

void byte_shuffle(std::span<const uint8_t> in, size_t element_size, std::span<uint8_t> out);
void byte_unshuffle(std::span<const uint8_t> in, size_t element_size, std::span<uint8_t> out);

// One Zstandard frame at `level`; deterministic for a given libzstd version and level.
std::vector<uint8_t> zstd_compress(std::span<const uint8_t> in, int level);
// Decompresses a frame that must hold exactly `expected_size` bytes and declare that content
// size in its header; the output grows only as bytes are produced and the decoder's window is
// bounded by expected_size, so a frame that lies about its size cannot make this allocate more
// than it really yields. Returns false (with a reason) on any mismatch or corrupt frame.
bool zstd_decompress(std::span<const uint8_t> in, uint64_t expected_size, std::vector<uint8_t>* out,
                     std::string* reason);

}  // namespace trillium::format
