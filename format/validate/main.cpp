// trillium-validate FILE... [--json] [--strict]: checks Trillium archives (format/spec/README.md)
// and prints every finding with its code; exit 0 valid, 1 invalid, 2 unreadable.
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <unistd.h>
#include <CLI/CLI.hpp>

#include "format/validate/validator.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Validates Trillium object and light archives (.glb with TRILLIUM_prt_relighting):\n"
      "the GLB container, the glTF JSON the archive relies on, Draco geometry, the\n"
      "extension against its schema, cross-references and the data. Object and light\n"
      "archives given together are checked for compatibility.\n"
      "Exit status: 0 valid, 1 invalid, 2 unreadable.",
      "trillium-validate"};
  std::vector<std::string> files;
  bool json_output = false, strict = false, progress = false, no_checksums = false;
  size_t max_findings = 10000;
  app.add_option("FILE", files, "archives to validate")->required();
  app.add_flag("--json", json_output, "print a JSON report (glTF-Validator style) instead of text")
      ->capture_default_str();
  app.add_flag("--strict", strict, "treat warnings as errors")->capture_default_str();
  app.add_option("--max-findings", max_findings, "findings listed per file (more are counted)")
      ->capture_default_str();
  app.add_flag("--progress", progress,
               "draw a progress bar on stderr even when it is not a terminal")
      ->capture_default_str();
  app.add_flag("--no-checksums", no_checksums,
               "do not verify bufferView checksums (Draco payloads' are still verified)")
      ->capture_default_str();
  trillium::format::ResourceBudget budget;
  app.add_option("--max-decoded-bytes", budget.decoded_bytes,
                 "resource budget: decoded bytes of every bufferView reference, summed")
      ->capture_default_str();
  app.add_option("--max-decompressions", budget.decompressions,
                 "resource budget: references to compressed bufferViews")
      ->capture_default_str();
  app.add_option("--max-atlas-texels", budget.atlas_texels,
                 "resource budget: texels of every visibility texture, summed")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  trillium::validate::Options options;
  options.strict = strict;
  options.max_findings = max_findings;
  options.verify_checksums = !no_checksums;
  options.budget = budget;
  if (progress || ::isatty(STDERR_FILENO)) {
    options.progress = [&](size_t file, size_t done, size_t total) {
      const int width = 30;
      const int filled = total ? static_cast<int>(width * done / total) : width;
      std::fprintf(stderr, "\r[%s%s] %3zu%% %s", std::string(filled, '#').c_str(),
                   std::string(width - filled, ' ').c_str(), total ? 100 * done / total : 100,
                   files[file].c_str());
      if (done == total) std::fprintf(stderr, "\r\033[K");
      std::fflush(stderr);
    };
  }
  std::vector<std::filesystem::path> paths(files.begin(), files.end());
  const trillium::validate::Report report = trillium::validate::validate_files(paths, options);
  if (json_output) {
    std::cout << trillium::validate::report_json(report).dump(2) << "\n";
  } else {
    std::cout << trillium::validate::report_text(report);
  }
  return report.exit_status();
}
