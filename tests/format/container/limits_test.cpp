// Limits are checked before allocation: hostile files that ask for absurd sizes are refused
// while the reader and validator allocate little. The test replaces the global operator new to
// measure the peak heap use of each validation.
#include <atomic>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <new>

#include <gtest/gtest.h>

#include "format/container/archive_io.h"
#include "format/validate/validator.h"
#include "tests/format/container/synthetic_archive.h"

namespace {

std::atomic<int64_t> g_current{0}, g_peak{0};

void* counted_alloc(size_t n) {
  void* p = std::malloc(n + 16);
  if (!p) throw std::bad_alloc();
  std::memcpy(p, &n, sizeof n);
  const int64_t now = g_current += static_cast<int64_t>(n);
  int64_t peak = g_peak.load();
  while (now > peak && !g_peak.compare_exchange_weak(peak, now)) {
  }
  return static_cast<char*>(p) + 16;
}

void counted_free(void* p) {
  if (!p) return;
  char* base = static_cast<char*>(p) - 16;
  size_t n;
  std::memcpy(&n, base, sizeof n);
  g_current -= static_cast<int64_t>(n);
  std::free(base);
}

}  // namespace

void* operator new(size_t n) {
  return counted_alloc(n);
}
void* operator new[](size_t n) {
  return counted_alloc(n);
}
void* operator new(size_t n, const std::nothrow_t&) noexcept {
  try {
    return counted_alloc(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](size_t n, const std::nothrow_t&) noexcept {
  try {
    return counted_alloc(n);
  } catch (...) {
    return nullptr;
  }
}
void operator delete(void* p) noexcept {
  counted_free(p);
}
void operator delete[](void* p) noexcept {
  counted_free(p);
}
void operator delete(void* p, size_t) noexcept {
  counted_free(p);
}
void operator delete[](void* p, size_t) noexcept {
  counted_free(p);
}

namespace trillium::format {
namespace {

using nlohmann::json;

struct Hostile {
  const char* name;
  std::vector<uint8_t> bytes;
  const char* code;
};

std::vector<uint8_t> le(std::initializer_list<uint32_t> words) {
  std::vector<uint8_t> out;
  for (uint32_t w : words) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(w >> (8 * i)));
  }
  return out;
}

std::vector<Hostile> hostile_files() {
  std::vector<Hostile> h;
  // 40 bytes that claim a 4 GB file with a 4 GB JSON chunk.
  std::vector<uint8_t> tiny = le({0x46546C67u, 2, 0xfffffff0u, 0xffffffe0u, 0x4E4F534Au});
  tiny.resize(40, ' ');
  h.push_back({"40 bytes claiming 4 GB", tiny, "TRL_GLB_CHUNK_OVERFLOW"});
  // Deep nesting that would overflow a recursive parser's stack.
  {
    std::string deep = "{\"asset\":" + std::string(200000, '[') + std::string(200000, ']') + "}";
    deep.resize((deep.size() + 3) / 4 * 4, ' ');
    std::vector<uint8_t> b = le({0x46546C67u, 2, static_cast<uint32_t>(20 + deep.size()),
                                 static_cast<uint32_t>(deep.size()), 0x4E4F534Au});
    b.insert(b.end(), deep.begin(), deep.end());
    h.push_back({"JSON nested 200000 deep", b, "TRL_JSON_TOO_DEEP"});
  }
  const std::vector<uint8_t> valid = object_archive_bytes(testing::synthetic_object());
  auto edit = [&](const char* name, const char* code, auto change) {
    json j = testing::glb_json(valid);
    change(j);
    h.push_back({name, testing::with_json(valid, j), code});
  };
  const std::string ext = kExtensionName;
  edit("itemCount 2^28", "TRL_VIEW_SIZE",
       [&](json& j) { j["extensions"][ext]["coefficientSets"][0]["itemCount"] = 268435456; });
  edit("entryCount 2^32 - 1", "TRL_COUNT_MISMATCH", [&](json& j) {
    j["extensions"][ext]["coefficientSets"][0]["bands"][2]["entryCount"] = 4294967295u;
  });
  edit("decodedByteLength 2^44", "TRL_COMPRESSION_RATIO", [&](json& j) {
    for (auto& v : j["bufferViews"]) {
      auto& e = v["extensions"][ext];
      if (e.value("compression", std::string()) == "zstd") {
        e["decodedByteLength"] = uint64_t{1} << 44;
        break;
      }
    }
  });
  edit("bufferView byteLength 2^40", "TRL_BUFFER_VIEW_BOUNDS",
       [&](json& j) { j["bufferViews"][3]["byteLength"] = uint64_t{1} << 40; });
  edit("accessor count 2^28", "TRL_GLTF_ACCESSOR",
       [&](json& j) { j["accessors"][0]["count"] = 1 << 28; });
  edit("accessor count 2^20 (Draco decodes fewer)", "TRL_DRACO_COUNT_MISMATCH", [&](json& j) {
    for (const auto& [semantic, a] : j["meshes"][0]["primitives"][0]["attributes"].items()) {
      j["accessors"][a.get<size_t>()]["count"] = 1 << 20;
    }
  });
  edit("weight texture 16384^2 x 64 lobes", "TRL_VIEW_SIZE", [&](json& j) {
    auto& w = j["extensions"][ext]["weightTextures"][0];
    w["width"] = w["height"] = 16384;
    w["lobeCount"] = 64;
  });
  edit("visibility 16384^2 texels", "TRL_VIEW_SIZE", [&](json& j) {
    auto& v = j["extensions"][ext]["visibility"][0];
    v["width"] = v["height"] = 16384;
  });
  // Decoded bytes summed over references: 70 weight textures share one 16 MiB view (1.1 GiB).
  h.push_back({"16 MiB view shared by 70 references", testing::shared_view_bomb(valid, 70),
               "TRL_LIMIT_DECODED_BYTES"});
  edit("visibility 16384^2 texels, tiny coverage", "TRL_LIMIT_ATLAS_TEXELS", [&](json& j) {
    auto& v = j["extensions"][ext]["visibility"][0];
    v["width"] = v["height"] = 16384;
  });
  edit("70000 coefficient sets", "TRL_SCHEMA_ARRAY_LENGTH", [&](json& j) {
    json& sets = j["extensions"][ext]["coefficientSets"];
    for (int i = 0; i < 70000; ++i) sets.push_back(i);
  });
  return h;
}

TEST(Limits, HostileSizesAreRefusedBeforeAllocation) {
  (void)BasisId::current(3);  // the shared basis cache is not the file's doing
  // The files are kept in <build>/tests/hostile/ to measure the tools on them (format/spec).
  const std::filesystem::path dir =
      std::filesystem::path(TRILLIUM_BINARY_DIR) / "tests" / "hostile";
  std::filesystem::create_directories(dir);
  for (const Hostile& h : hostile_files()) {
    std::string file = h.name;
    for (char& c : file) {
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '-';
    }
    std::ofstream(dir / (file + ".glb"), std::ios::binary)
        .write(reinterpret_cast<const char*>(h.bytes.data()), std::streamsize(h.bytes.size()));
    const int64_t base = g_current.load();
    g_peak = base;
    const validate::FileReport r = validate::validate_bytes(h.bytes, h.name);
    const int64_t peak = g_peak.load() - base;
    bool found = false;
    for (const Finding& f : r.findings) found |= f.code == h.code;
    EXPECT_TRUE(found) << h.name << ": expected " << h.code;
    // The JSON itself is parsed (a DOM of the text), and the reports are kept; nothing else may
    // grow with what the file claims.
    const int64_t allowed = (int64_t{16} << 20) + 64 * static_cast<int64_t>(h.bytes.size());
    EXPECT_LT(peak, allowed) << h.name << ": peak heap " << peak << " bytes";
    std::printf("%-36s %-26s peak heap %8.2f MiB for a %8zu-byte file\n", h.name, h.code,
                peak / 1048576.0, h.bytes.size());
    g_peak = g_current.load();
    try {
      ArchiveReader::from_bytes(h.bytes, h.name).read_object();
      ADD_FAILURE() << h.name << " was read";
    } catch (const ArchiveError&) {
    }
    EXPECT_LT(g_peak.load() - base, allowed) << h.name << " (reader)";
  }
}

}  // namespace
}  // namespace trillium::format
