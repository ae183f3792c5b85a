// Builds small glTF files for the tests: buffer views, accessors and the two containers.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "format/container/glb.h"

namespace trillium::pipeline::testing {

constexpr int kFloat = 5126, kUnsignedShort = 5123, kUnsignedInt = 5125;

struct GltfBuilder {
  nlohmann::json doc = {{"asset", {{"version", "2.0"}}},
                        {"bufferViews", nlohmann::json::array()},
                        {"accessors", nlohmann::json::array()}};
  std::string bin;

  int view(const void* data, size_t bytes, size_t stride = 0) {
    while (bin.size() % 4) bin.push_back('\0');
    nlohmann::json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes}};
    if (stride) v["byteStride"] = stride;
    bin.append(static_cast<const char*>(data), bytes);
    doc["bufferViews"].push_back(v);
    return int(doc["bufferViews"].size() - 1);
  }
  int accessor(int view_index, int component_type, size_t count, const char* type,
               size_t offset = 0) {
    nlohmann::json a = {{"componentType", component_type}, {"count", count}, {"type", type}};
    if (view_index >= 0) {
      a["bufferView"] = view_index;
      a["byteOffset"] = offset;
    }
    doc["accessors"].push_back(a);
    return int(doc["accessors"].size() - 1);
  }
  int floats(const std::vector<float>& v, const char* type, int per) {
    return accessor(view(v.data(), v.size() * 4), kFloat, v.size() / per, type);
  }
  int indices(const std::vector<uint16_t>& v) {
    return accessor(view(v.data(), v.size() * 2), kUnsignedShort, v.size(), "SCALAR");
  }

  void write_gltf(const std::filesystem::path& file) {
    const std::string bin_name = file.stem().string() + ".bin";
    std::ofstream(file.parent_path() / bin_name, std::ios::binary) << bin;
    nlohmann::json d = doc;
    d["buffers"] = {{{"uri", bin_name}, {"byteLength", bin.size()}}};
    std::ofstream(file) << d.dump(1);
  }
  void write_glb(const std::filesystem::path& file) {
    nlohmann::json d = doc;
    d["buffers"] = {{{"byteLength", bin.size()}}};
    const std::vector<uint8_t> out =
        format::make_glb(d.dump(), {reinterpret_cast<const uint8_t*>(bin.data()), bin.size()});
    std::ofstream(file, std::ios::binary)
        .write(reinterpret_cast<const char*>(out.data()), std::streamsize(out.size()));
  }
};

}  // namespace trillium::pipeline::testing
