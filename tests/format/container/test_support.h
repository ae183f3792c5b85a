// Helpers shared by the container tests: geometry as a multiset of triangles (vertex order and
// triangle rotation are Draco's to choose), and file bytes (scratch directories: tests/support).
#pragma once

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "format/container/archive.h"
#include "tests/support/files.h"  // ScratchDir

namespace trillium::testing {

// Each triangle as the concatenated attribute values of its corners, rotated to start at the
// smallest corner (orientation kept); the multiset of them is the geometry up to vertex order.
inline std::multiset<std::vector<float>> triangles(const format::Primitive& p) {
  auto corner = [&](uint32_t v) {
    std::vector<float> k;
    auto put = [&](const auto& arr) {
      if (arr.empty()) return;
      for (int c = 0; c < arr[v].length(); ++c) k.push_back(arr[v][c]);
    };
    put(p.positions);
    put(p.normals);
    put(p.atlas_uv);
    put(p.frame_tangent);
    put(p.uv0);
    put(p.tangents);
    return k;
  };
  std::multiset<std::vector<float>> out;
  for (size_t f = 0; f + 2 < p.indices.size(); f += 3) {
    const std::vector<float> c[3] = {corner(p.indices[f]), corner(p.indices[f + 1]),
                                     corner(p.indices[f + 2])};
    const int r = static_cast<int>(std::min_element(c, c + 3) - c);
    std::vector<float> all;
    for (int k = 0; k < 3; ++k) all.insert(all.end(), c[(r + k) % 3].begin(), c[(r + k) % 3].end());
    out.insert(std::move(all));
  }
  return out;
}

inline std::vector<uint8_t> read_bytes(const std::filesystem::path& p) {
  FILE* f = std::fopen(p.c_str(), "rb");
  std::vector<uint8_t> b;
  if (!f) return b;
  std::fseek(f, 0, SEEK_END);
  b.resize(static_cast<size_t>(std::ftell(f)));
  std::fseek(f, 0, SEEK_SET);
  if (!b.empty() && std::fread(b.data(), 1, b.size(), f) != b.size()) b.clear();
  std::fclose(f);
  return b;
}

inline void write_bytes(const std::filesystem::path& p, const std::vector<uint8_t>& b) {
  FILE* f = std::fopen(p.c_str(), "wb");
  ASSERT_NE(f, nullptr) << p;
  ASSERT_EQ(std::fwrite(b.data(), 1, b.size(), f), b.size());
  std::fclose(f);
}

}  // namespace trillium::testing
