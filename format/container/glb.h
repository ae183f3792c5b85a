// The GLB container (glTF 2.0, "GLB File Format Specification"):
//
//   offset 0   uint32 magic 0x46546C67 ("glTF")   uint32 version 2   uint32 length (whole file)
//   offset 12  chunk 0: uint32 chunkLength, uint32 chunkType 0x4E4F534A ("JSON"), JSON text
//              (UTF-8, padded with spaces to a multiple of 4)
//   then       chunk 1 (optional): chunkLength, chunkType 0x004E4942 ("BIN\0"), binary buffer
//              (padded with zeros to a multiple of 4)
//   then       chunks of other types, which readers ignore
//
// Trillium writers pad the JSON so that the BIN data starts at a file offset that is a multiple
// of 8 (and align every bufferView to 8 inside it), so a mapped or read archive can be used in
// place by 8-byte types.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "format/container/byte_source.h"
#include "format/container/diagnostics.h"

namespace trillium::format {

inline constexpr uint32_t kGlbMagic = 0x46546C67u;
inline constexpr uint32_t kGlbVersion = 2;
inline constexpr uint32_t kChunkJson = 0x4E4F534Au;
inline constexpr uint32_t kChunkBin = 0x004E4942u;
inline constexpr uint64_t kGlbHeaderBytes = 12;
inline constexpr uint64_t kChunkHeaderBytes = 8;

struct GlbLayout {
  uint64_t file_size = 0;
  uint64_t end = 0;  // min(header length, file size): the bytes the chunks may use
  uint64_t json_offset = 0, json_length = 0;
  bool has_bin = false;
  uint64_t bin_offset = 0, bin_length = 0;
};

// Reads and checks the header and the chunk table (not the chunk data). Reports every finding;
// returns nullopt when no JSON chunk can be located.
std::optional<GlbLayout> parse_glb(const ByteSource& source, Diagnostics& diag);

// JSON padding so that the BIN chunk's data starts 8-aligned: the padded JSON length.
uint64_t padded_json_length(uint64_t json_length);
// Header and JSON chunk header for a file of the given padded chunk lengths (bin_length 0: no
// BIN chunk).
std::vector<uint8_t> glb_prefix(uint64_t padded_json_length, uint64_t padded_bin_length);
// The header of a chunk of the given type whose (padded) data is `padded_length` bytes.
std::array<uint8_t, kChunkHeaderBytes> chunk_header(uint64_t padded_length, uint32_t type);

// A whole GLB of a JSON text and a binary buffer (empty: no BIN chunk), the JSON padded with
// spaces and the buffer with zeros to a multiple of 4. The BIN data is not 8-aligned: for
// importers and tests that hand a document to another glTF reader; archives are written with
// padded_json_length and glb_prefix.
std::vector<uint8_t> make_glb(std::string_view json, std::span<const uint8_t> bin);

}  // namespace trillium::format
