// Memory per part of a resident scene, CPU and GPU bytes side by side.
//
// Parts are named "geometry", "visibility/item-map", "visibility/band0", ..., "brdf/slices",
// "weights", "normal-maps", "lighting/prefiltered", "lighting/table", "paper/...",
// "basis-tables", "targets". CPU bytes are what the ResidentScene holds for shading; GPU bytes
// what the renderer allocated in buffers and textures (drivers may pad).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace trillium::runtime {

struct PartMemory {
  std::string part;
  uint64_t cpu_bytes = 0;
  uint64_t gpu_bytes = 0;
};

struct MemoryReport {
  std::vector<PartMemory> parts;  // in order of first mention

  PartMemory& part(const std::string& name);
  void add_cpu(const std::string& name, uint64_t bytes) { part(name).cpu_bytes += bytes; }
  void add_gpu(const std::string& name, uint64_t bytes) { part(name).gpu_bytes += bytes; }
  // Adds every part of `other` (cpu and gpu bytes).
  void merge(const MemoryReport& other);
  uint64_t total_cpu() const;
  uint64_t total_gpu() const;
  // [{"part": .., "cpu_bytes": .., "gpu_bytes": ..}, ...] plus a "total" entry.
  nlohmann::json to_json() const;
  // A fixed-width table for terminals.
  std::string table() const;
};

}  // namespace trillium::runtime
