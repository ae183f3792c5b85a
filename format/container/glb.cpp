#include "format/container/glb.h"

#include <cstring>
#include <string>

#include "format/container/limits.h"

namespace trillium::format {
namespace {

uint32_t le32(const uint8_t* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

void put32(std::vector<uint8_t>& out, uint32_t v) {
  const size_t at = out.size();
  out.resize(at + 4);
  std::memcpy(&out[at], &v, 4);
}

std::string chunk_type_name(uint32_t t) {
  if (t == kChunkBin) return "BIN";
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((t >> (8 * i)) & 0xff);
    s += (c >= 0x20 && c < 0x7f) ? c : '?';
  }
  return s;
}

constexpr int kMaxChunks = 4096;

}  // namespace

std::optional<GlbLayout> parse_glb(const ByteSource& source, Diagnostics& diag) {
  GlbLayout g;
  g.file_size = source.size();
  uint8_t header[kGlbHeaderBytes];
  if (g.file_size < kGlbHeaderBytes || !source.read(0, header)) {
    // Check the magic of what is there, so a short non-GLB file is named for what it is.
    uint8_t partial[4] = {};
    const size_t n = static_cast<size_t>(std::min<uint64_t>(4, g.file_size));
    if (n == 4 && source.read(0, {partial, 4}) && le32(partial) != kGlbMagic) {
      diag.report("TRL_GLB_MAGIC", "", "the file does not start with 'glTF'", 0);
      return std::nullopt;
    }
    diag.report(
        "TRL_GLB_TRUNCATED", "",
        "file of " + std::to_string(g.file_size) + " bytes ends inside the 12-byte GLB header",
        g.file_size);
    return std::nullopt;
  }
  if (le32(header) != kGlbMagic) {
    diag.report("TRL_GLB_MAGIC", "", "the file does not start with 'glTF' (not a .glb)", 0);
    return std::nullopt;
  }
  const uint32_t version = le32(header + 4);
  if (version != kGlbVersion) {
    diag.report("TRL_GLB_VERSION", "",
                "GLB container version " + std::to_string(version) + ", expected 2", 4);
    return std::nullopt;
  }
  const uint64_t length = le32(header + 8);
  if (length > g.file_size) {
    diag.report("TRL_GLB_TRUNCATED", "",
                "the header says " + std::to_string(length) + " bytes but the file has " +
                    std::to_string(g.file_size),
                g.file_size);
  } else if (length < g.file_size) {
    diag.report("TRL_GLB_LENGTH_MISMATCH", "",
                "the header says " + std::to_string(length) + " bytes but the file has " +
                    std::to_string(g.file_size) + " (trailing data)",
                8);
  }
  g.end = std::min(length, g.file_size);

  bool have_json = false;
  uint64_t at = kGlbHeaderBytes;
  for (int index = 0; at < g.end; ++index) {
    if (index >= kMaxChunks) {
      diag.report("TRL_LIMIT", "", "more than " + std::to_string(kMaxChunks) + " chunks", at);
      break;
    }
    uint8_t ch[kChunkHeaderBytes];
    if (g.end - at < kChunkHeaderBytes || !source.read(at, ch)) {
      diag.report("TRL_GLB_TRUNCATED", "", "the file ends inside a chunk header", at);
      break;
    }
    const uint64_t chunk_length = le32(ch);
    const uint32_t type = le32(ch + 4);
    const uint64_t data = at + kChunkHeaderBytes;
    if (chunk_length % 4 != 0) {
      diag.report("TRL_GLB_CHUNK_UNALIGNED", "",
                  chunk_type_name(type) + " chunk length " + std::to_string(chunk_length) +
                      " is not a multiple of 4",
                  at);
    }
    if (chunk_length > g.end - data) {
      diag.report("TRL_GLB_CHUNK_OVERFLOW", "",
                  chunk_type_name(type) + " chunk of " + std::to_string(chunk_length) +
                      " bytes runs past the end of the data (" + std::to_string(g.end - data) +
                      " bytes left)",
                  at);
      if (index == 0 && type == kChunkJson) return std::nullopt;
      break;
    }
    if (chunk_length == 0) {
      diag.report("TRL_GLB_EMPTY_CHUNK", "", chunk_type_name(type) + " chunk is empty", at);
    }
    if (index == 0) {
      if (type != kChunkJson) {
        diag.report("TRL_GLB_UNEXPECTED_CHUNK", "",
                    "the first chunk is '" + chunk_type_name(type) + "', expected JSON", at);
        return std::nullopt;
      }
      have_json = true;
      g.json_offset = data;
      g.json_length = chunk_length;
    } else if (type == kChunkJson) {
      diag.report("TRL_GLB_UNEXPECTED_CHUNK", "", "a second JSON chunk", at);
    } else if (type == kChunkBin) {
      if (index != 1 || g.has_bin) {
        diag.report("TRL_GLB_UNEXPECTED_CHUNK", "",
                    "a BIN chunk must be the second chunk, and only one may exist", at);
      } else {
        g.has_bin = true;
        g.bin_offset = data;
        g.bin_length = chunk_length;
        if (data % 8 != 0) {
          diag.report(
              "TRL_GLB_MISALIGNED_BIN", "",
              "BIN data starts at file offset " + std::to_string(data) + ", not a multiple of 8",
              at);
        }
      }
    } else {
      diag.report("TRL_GLB_UNKNOWN_CHUNK", "",
                  "chunk of unknown type '" + chunk_type_name(type) + "' (ignored)", at);
    }
    at = data + chunk_length;
  }
  if (!have_json) return std::nullopt;
  return g;
}

uint64_t padded_json_length(uint64_t n) {
  // BIN data offset = 12 + 8 + padded + 8 must be a multiple of 8: padded = 4 (mod 8).
  uint64_t p = (n + 3) / 4 * 4;
  if (p % 8 != 4) p += 4;
  return p;
}

std::vector<uint8_t> glb_prefix(uint64_t padded_json, uint64_t padded_bin) {
  std::vector<uint8_t> out;
  const uint64_t total = kGlbHeaderBytes + kChunkHeaderBytes + padded_json +
                         (padded_bin ? kChunkHeaderBytes + padded_bin : 0);
  put32(out, kGlbMagic);
  put32(out, kGlbVersion);
  put32(out, static_cast<uint32_t>(total));
  const auto json_header = chunk_header(padded_json, kChunkJson);
  out.insert(out.end(), json_header.begin(), json_header.end());
  return out;
}

std::array<uint8_t, kChunkHeaderBytes> chunk_header(uint64_t padded_length, uint32_t type) {
  std::array<uint8_t, kChunkHeaderBytes> header;
  const uint32_t length = static_cast<uint32_t>(padded_length);
  std::memcpy(header.data(), &length, 4);
  std::memcpy(header.data() + 4, &type, 4);
  return header;
}

std::vector<uint8_t> make_glb(std::string_view json, std::span<const uint8_t> bin) {
  const uint64_t padded_json = (json.size() + 3) / 4 * 4, padded_bin = (bin.size() + 3) / 4 * 4;
  std::vector<uint8_t> out = glb_prefix(padded_json, padded_bin);
  out.insert(out.end(), json.begin(), json.end());
  out.resize(out.size() + (padded_json - json.size()), ' ');
  if (!bin.empty()) {
    const auto bin_header = chunk_header(padded_bin, kChunkBin);
    out.insert(out.end(), bin_header.begin(), bin_header.end());
    out.insert(out.end(), bin.begin(), bin.end());
    out.resize(out.size() + (padded_bin - bin.size()), 0);
  }
  return out;
}

}  // namespace trillium::format
