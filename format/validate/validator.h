// trillium-validate's engine: every check of the container (format/container/archive_parser.h),
// run in collecting mode over whole files, plus the checks that need more than one file.
//
// A report lists every finding with its stable code, severity, JSON pointer and/or byte offset
// and message, as Khronos' glTF-Validator does, and an "info" summary (kind, version, basis,
// counts, and the stored and decoded bytes of each part). Exit status of the tool: 0 valid, 1
// invalid (an error; or a warning under --strict), 2 unreadable (a file cannot be read at all).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "format/container/archive.h"
#include "format/container/archive_io.h"
#include "format/container/diagnostics.h"

namespace trillium::validate {

struct Options {
  bool strict = false;          // warnings count as errors
  size_t max_findings = 10000;  // per file; further findings are counted, not listed
  bool verify_checksums = true;
  bool verify_draco_checksums = true;  // even without verify_checksums (format::ReadOptions)
  // The reader's resource budget (format/container/limits.h): a file beyond it is reported
  // (TRL_LIMIT_*) before any of its data is decoded.
  format::ResourceBudget budget;
  // progress(file index, done, total) during the data pass.
  std::function<void(size_t, size_t, size_t)> progress;
};

struct FileReport {
  std::string path;
  bool readable = true;  // false: the file could not be read at all (exit status 2)
  std::optional<format::ArchiveKind> kind;
  std::optional<format::BasisId> basis;
  std::vector<format::Finding> findings;
  size_t errors = 0, warnings = 0, infos = 0, hints = 0, dropped = 0;
  nlohmann::json info = nlohmann::json::object();
};

struct Report {
  std::vector<FileReport> files;
  std::vector<format::Finding> compatibility;  // findings about files taken together
  size_t compatibility_errors = 0;
  // 0 valid, 1 invalid, 2 unreadable.
  int exit_status() const;
};

FileReport validate_bytes(std::span<const uint8_t> bytes, const std::string& name,
                          const Options& options = {}, size_t file_index = 0);
FileReport validate_file(const std::filesystem::path& path, const Options& options = {},
                         size_t file_index = 0);
// Validates each file, then every object archive against every light archive (basis level,
// names and checksum must agree).
Report validate_files(const std::vector<std::filesystem::path>& paths, const Options& options = {});
void check_compatibility(Report& report);

std::string report_text(const Report& report);
nlohmann::json report_json(const Report& report);

}  // namespace trillium::validate
