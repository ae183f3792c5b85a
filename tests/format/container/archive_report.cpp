// trillium-archive-report [--level L] [--atlas N] [--keep K] [--rays R] [--encoding E]: writes
// a synthetic object archive (synthetic_archive.h: realistic sparse visibility) with and without
// the lossless stage and prints the bytes of each part, raw (as the data model holds them) and
// stored (in the file). The figures of the container's closing note come from this tool.
#include <chrono>
#include <cstdio>
#include <map>
#include <string>

#include <CLI/CLI.hpp>

#include "format/container/archive_io.h"
#include "tests/format/container/synthetic_archive.h"

int main(int argc, char** argv) {
  using namespace trillium;
  CLI::App app{"Archive sizes per part for a synthetic bake", "trillium-archive-report"};
  testing::SyntheticOptions o;
  o.level = 5;
  o.atlas_size = 64;
  o.keep = 128;
  o.rays_per_leaf = 64;
  std::string encoding = "snorm16";
  int zstd_level = format::WriteOptions{}.zstd_level;
  app.add_option("--level", o.level, "basis level")->capture_default_str();
  app.add_option("--atlas", o.atlas_size, "atlas side in texels (two atlases)")
      ->capture_default_str();
  app.add_option("--keep", o.keep, "kept wavelet nodes per texel")->capture_default_str();
  bool dense = false;
  app.add_flag("--dense", dense, "keep every node, in the dense layout (the paper's setting)")
      ->capture_default_str();
  app.add_option("--rays", o.rays_per_leaf, "rays per leaf of the simulated bake (0: exact)")
      ->capture_default_str();
  app.add_option("--encoding", encoding, "float32, float16, snorm16 or snorm8")
      ->capture_default_str();
  app.add_option("--zstd-level", zstd_level, "Zstandard level of the lossless stage")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (dense) o.keep = testing::kKeepAll;
  if (!format::parse_encoding(encoding, &o.encoding)) {
    std::fprintf(stderr, "trillium-archive-report: unknown encoding '%s'\n", encoding.c_str());
    return 1;
  }
  const format::ObjectArchive a = testing::synthetic_object(o);
  format::WriteOptions with, without;
  with.zstd_level = zstd_level;
  without.lossless = false;
  format::ArchiveStats s1, s0;
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const std::vector<uint8_t> bytes = format::object_archive_bytes(a, with, &s1);
  const auto t1 = clock::now();
  format::WriteOptions unverified = with;
  unverified.verify = false;
  format::object_archive_bytes(a, unverified);
  const auto t2 = clock::now();
  const format::ObjectArchive back = format::ArchiveReader::from_bytes(bytes).read_object();
  const auto t3 = clock::now();
  format::object_archive_bytes(a, without, &s0);
  auto ms = [](auto d) { return std::chrono::duration<double, std::milli>(d).count(); };
  size_t texels = 0;
  for (const auto& v : a.visibility) texels += v.coefficients.item_count;
  std::printf("level %d, %zu covered texels, %s per texel, %s, %d rays per leaf\n", o.level, texels,
              dense ? "every node (dense)" : (std::to_string(o.keep) + " kept nodes").c_str(),
              encoding.c_str(), o.rays_per_leaf);
  std::printf("%-28s %12s %14s %12s %8s\n", "part", "raw bytes", "no lossless", "lossless",
              "ratio");
  std::map<std::string, uint64_t> no_lossless;
  for (const auto& p : s0.parts) no_lossless[p.part] = p.stored_bytes;
  uint64_t raw = 0;
  for (auto p : s1.parts) {
    if (p.part == "json") p.raw_bytes = no_lossless["json"];  // the JSON without stage fields
    raw += p.raw_bytes;
    std::printf("%-28s %12llu %14llu %12llu %8.3f\n", p.part.c_str(),
                (unsigned long long)p.raw_bytes, (unsigned long long)no_lossless[p.part],
                (unsigned long long)p.stored_bytes,
                p.raw_bytes ? double(p.stored_bytes) / p.raw_bytes : 0.0);
  }
  std::printf("%-28s %12llu %14llu %12llu %8.3f\n", "file", (unsigned long long)raw,
              (unsigned long long)s0.file_bytes, (unsigned long long)s1.file_bytes,
              double(s1.file_bytes) / raw);
  std::printf(
      "write %.0f ms (verification included; %.0f ms without), read everything %.0f ms; "
      "read back %s\n",
      ms(t1 - t0), ms(t2 - t1), ms(t3 - t2),
      back.visibility == a.visibility ? "identical" : "DIFFERENT");
  return 0;
}
