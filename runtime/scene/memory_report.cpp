#include "runtime/scene/memory_report.h"

#include <fmt/core.h>

namespace trillium::runtime {

PartMemory& MemoryReport::part(const std::string& name) {
  for (PartMemory& p : parts) {
    if (p.part == name) return p;
  }
  parts.push_back({name, 0, 0});
  return parts.back();
}

void MemoryReport::merge(const MemoryReport& other) {
  for (const PartMemory& p : other.parts) {
    PartMemory& q = part(p.part);
    q.cpu_bytes += p.cpu_bytes;
    q.gpu_bytes += p.gpu_bytes;
  }
}

uint64_t MemoryReport::total_cpu() const {
  uint64_t s = 0;
  for (const PartMemory& p : parts) s += p.cpu_bytes;
  return s;
}

uint64_t MemoryReport::total_gpu() const {
  uint64_t s = 0;
  for (const PartMemory& p : parts) s += p.gpu_bytes;
  return s;
}

nlohmann::json MemoryReport::to_json() const {
  nlohmann::json a = nlohmann::json::array();
  for (const PartMemory& p : parts) {
    a.push_back({{"part", p.part}, {"cpu_bytes", p.cpu_bytes}, {"gpu_bytes", p.gpu_bytes}});
  }
  a.push_back({{"part", "total"}, {"cpu_bytes", total_cpu()}, {"gpu_bytes", total_gpu()}});
  return a;
}

std::string MemoryReport::table() const {
  std::string s = fmt::format("{:<28} {:>14} {:>14}\n", "part", "CPU bytes", "GPU bytes");
  for (const PartMemory& p : parts) {
    s += fmt::format("{:<28} {:>14} {:>14}\n", p.part, p.cpu_bytes, p.gpu_bytes);
  }
  s += fmt::format("{:<28} {:>14} {:>14}\n", "total", total_cpu(), total_gpu());
  return s;
}

}  // namespace trillium::runtime
