// The damaged-archive corpus: every variant is reported with its expected code and severity, no
// variant crashes the validator or the reader, and the reader refuses exactly the variants the
// validator finds an error in. The table (variant -> codes) is written to
// <build>/tests/validate_corpus.md.
#include "tests/format/validate/corpus.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>

#include <unistd.h>

#include <gtest/gtest.h>

#include "format/container/archive_io.h"
#include "format/validate/validator.h"
#include "tests/format/container/synthetic_archive.h"

namespace trillium::validate {
namespace {

using format::Finding;
using format::Severity;

bool has(const std::vector<Finding>& f, const std::string& code, Severity s) {
  for (const Finding& x : f) {
    if (x.code == code && x.severity == s) return true;
  }
  return false;
}

// What the reader makes of the bytes: true when it reads everything without an error.
bool reader_accepts(const std::vector<uint8_t>& bytes,
                    const std::optional<format::ResourceBudget>& budget = std::nullopt) {
  try {
    format::ReadOptions options;
    if (budget) options.budget = *budget;
    const format::ArchiveReader r = format::ArchiveReader::from_bytes(bytes, "<memory>", options);
    if (r.kind() == format::ArchiveKind::kObject) {
      r.read_object();
    } else {
      r.read_light();
    }
    return true;
  } catch (const format::ArchiveError&) {
    return false;
  }
}

TEST(Corpus, EveryDamagedVariantIsReportedWithItsCode) {
  const std::vector<testing::Variant> corpus = testing::damaged_corpus();
  ASSERT_GE(corpus.size(), 30u);
  std::ofstream table(std::string(TRILLIUM_BINARY_DIR) + "/tests/validate_corpus.md");
  table << "| variant | expected | all codes reported (severity) |\n|---|---|---|\n";
  for (const testing::Variant& v : corpus) {
    Report report;
    Options options;
    if (v.budget) options.budget = *v.budget;
    report.files.push_back(validate_bytes(v.bytes, v.name, options));
    if (!v.light.empty()) report.files.push_back(validate_bytes(v.light, v.name + " (light)"));
    check_compatibility(report);
    std::vector<Finding> all = report.files[0].findings;
    all.insert(all.end(), report.compatibility.begin(), report.compatibility.end());
    EXPECT_TRUE(has(all, v.code, v.severity))
        << v.name << ": expected " << v.code << " (" << format::severity_name(v.severity) << ")\n"
        << report_text(report);
    std::string codes;
    for (const Finding& f : all) {
      if (codes.find(f.code) != std::string::npos) continue;
      codes += (codes.empty() ? "" : ", ") + f.code + " (" +
               std::string(format::severity_name(f.severity)) + ")";
    }
    table << "| " << v.name << " | " << v.code << " | " << codes << " |\n";
    std::printf("%-48s -> %s\n", v.name.c_str(), codes.c_str());
    // The reader refuses what has an error, and reads what has none.
    const bool errors = report.files[0].errors > 0;
    EXPECT_EQ(reader_accepts(v.bytes, v.budget), !errors) << v.name;
    EXPECT_EQ(report.exit_status(), errors || report.compatibility_errors ? 1 : 0) << v.name;
  }
}

// Memory stays bounded when measured: trillium-validate on every corpus file under a hard
// address-space limit of 2 GiB ends within 30 s with the exit status of the in-process report
// (0 valid, 1 invalid) and, when invalid, names the expected code: no crash, hang or OOM kill.
TEST(Corpus, TheValidatorToolEndsUnderA2GiBAddressSpaceLimit) {
  const std::vector<testing::Variant> corpus = testing::damaged_corpus();
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / ("corpus-rlimit-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  size_t n = 0;
  for (const testing::Variant& v : corpus) {
    const std::filesystem::path file = dir / (std::to_string(n++) + ".glb");
    std::ofstream(file, std::ios::binary)
        .write(reinterpret_cast<const char*>(v.bytes.data()), std::streamsize(v.bytes.size()));
    Options options;
    if (v.budget) options.budget = *v.budget;
    const FileReport report = validate_bytes(v.bytes, v.name, options);
    const int expected = report.errors > 0 ? 1 : 0;
    const testing::LimitedRun r = testing::run_limited(
        std::string(TRILLIUM_VALIDATE_TOOL) + testing::budget_flags(v, false) + " " + file.string(),
        uint64_t{2} << 30, 30);
    EXPECT_EQ(r.status, expected) << v.name << " (124: past 30 s, -1: killed)\n" << r.out;
    if (expected == 1 && v.severity == Severity::kError) {
      EXPECT_NE(r.out.find(v.code), std::string::npos) << v.name << "\n" << r.out;
    }
  }
  std::filesystem::remove_all(dir);
  EXPECT_GT(n, 200u);
}

TEST(Corpus, TruncationAtManyOffsetsIsAlwaysReported) {
  for (const testing::Variant& v : testing::truncations(97)) {
    const FileReport r = validate_bytes(v.bytes, v.name);
    EXPECT_TRUE(has(r.findings, "TRL_GLB_TRUNCATED", Severity::kError)) << v.name << "\n"
                                                                        << r.findings.size();
    EXPECT_FALSE(reader_accepts(v.bytes)) << v.name;
  }
}

// Single-bit flips all over the file: every one in the binary chunk is reported (checksums
// cover the bufferViews, the padding between them must be zeros); in the JSON they are caught
// or harmless; and the reader refuses exactly the flips the validator finds an error in.
TEST(Corpus, BitFlipsNeverGoUnnoticedInTheBinaryChunk) {
  const std::vector<uint8_t> valid = format::object_archive_bytes(testing::synthetic_object());
  size_t flips = 0;
  for (size_t at = 20; at < valid.size(); at += 331) {
    for (int bit : {0, 5}) {
      std::vector<uint8_t> b = valid;
      b[at] ^= static_cast<uint8_t>(1u << bit);
      const FileReport r = validate_bytes(b, "flip");
      const uint32_t json_length =
          valid[12] | valid[13] << 8 | valid[14] << 16 | uint32_t{valid[15]} << 24;
      if (at >= 20 + json_length + 8) {
        // Bytes of bufferViews are covered by checksums, the padding between them must be zeros.
        EXPECT_GT(r.errors + r.warnings, 0u)
            << "bit " << bit << " of byte " << at << " in the BIN chunk went unnoticed";
      }
      EXPECT_EQ(reader_accepts(b), r.errors == 0) << "byte " << at;
      ++flips;
    }
  }
  EXPECT_GT(flips, 400u);
}

}  // namespace
}  // namespace trillium::validate
