// trillium merge SHARD... -o OBJECT.glb: joins `trillium bake --shard I/N` archives into the
// single bake's bytes (pipeline/bake/object_bake.h merge_shards).
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "format/container/archive_io.h"
#include "pipeline/bake/object_bake.h"

namespace trillium::cli {

void register_merge(CLI::App& app) {
  auto shards = std::make_shared<std::vector<std::string>>();
  auto output = std::make_shared<std::string>();
  auto* cmd =
      app.add_subcommand("merge", "Join the archives of `trillium bake --shard I/N` into one");
  cmd->add_option("shards", *shards, "Shard archives (all N of them, any order)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", *output, "Object archive to write")->required();
  cmd->callback([shards, output] {
    std::vector<format::ObjectArchive> parts;
    for (const std::string& s : *shards) parts.push_back(format::read_object_archive(s));
    const format::ObjectArchive merged = pipeline::merge_shards(parts, *shards);
    const format::ArchiveStats stats = format::write_object_archive(*output, merged);
    fmt::print("merged {} shards -> {} ({} bytes)\n", shards->size(), *output, stats.file_bytes);
  });
}

}  // namespace trillium::cli
