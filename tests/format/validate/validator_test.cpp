// The validator on valid archives and pairs, its severities, its JSON report, and the
// trillium-validate tool's exit statuses.
#include "format/validate/validator.h"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "format/container/archive_io.h"
#include "tests/format/container/synthetic_archive.h"
#include "tests/format/container/test_support.h"
#include "tests/support/run_command.h"

namespace trillium::validate {
namespace {

TEST(Validator, ValidArchivesHaveNoFindings) {
  for (const auto& bytes : {format::object_archive_bytes(testing::synthetic_object()),
                            format::light_archive_bytes(testing::synthetic_light())}) {
    const FileReport r = validate_bytes(bytes, "a.glb");
    EXPECT_TRUE(r.findings.empty()) << report_text(Report{{r}, {}, 0});
    ASSERT_TRUE(r.kind.has_value());
    EXPECT_EQ(r.info["basis"]["level"], 3);
    uint64_t stored = 0;
    for (const auto& p : r.info["parts"]) stored += p["storedBytes"].get<uint64_t>();
    EXPECT_LE(stored, bytes.size());
  }
}

// A bufferView nothing refers to is checked by its checksum alone: never decompressed, so its
// decodedByteLength (within the ratio cap) costs nothing; a wrong checksum is still an error.
TEST(Validator, UnreferencedViewsAreCheckedButNotDecoded) {
  const std::vector<uint8_t> object = format::object_archive_bytes(testing::synthetic_object());
  nlohmann::json j = testing::glb_json(object);
  // 64 KiB of garbage that claims to be a zstd frame of 256 MiB: decoding it would fail (and
  // a real frame of that size would allocate its 256 MiB).
  std::vector<uint8_t> garbage(65536);
  for (size_t i = 0; i < garbage.size(); ++i) garbage[i] = static_cast<uint8_t>(i * 131 + 7);
  size_t view = 0;
  const std::vector<uint8_t> unused = testing::with_appended_view(
      object, j, garbage, {{"compression", "zstd"}, {"decodedByteLength", 256u << 20}}, &view);
  const FileReport r = validate_bytes(unused, "unused view");
  EXPECT_EQ(r.errors, 0u);
  for (const format::Finding& f : r.findings) EXPECT_NE(f.code, "TRL_COMPRESSION_INVALID");
  j["bufferViews"][view]["extensions"][format::kExtensionName]["checksum"] = "0123456789abcdef";
  const FileReport bad = validate_bytes(testing::with_json(unused, j), "unused view, bad checksum");
  bool mismatch = false;
  for (const format::Finding& f : bad.findings) {
    mismatch |=
        f.code == "TRL_CHECKSUM_MISMATCH" && f.pointer == "/bufferViews/" + std::to_string(view);
  }
  EXPECT_TRUE(mismatch);
}

TEST(Validator, StrictTurnsWarningsIntoErrors) {
  const std::vector<uint8_t> bytes = format::object_archive_bytes(testing::synthetic_object());
  nlohmann::json j = testing::glb_json(bytes);
  j["extensionsRequired"].push_back(format::kExtensionName);
  const std::vector<uint8_t> warned = testing::with_json(bytes, j);
  const FileReport normal = validate_bytes(warned, "w.glb");
  EXPECT_EQ(normal.errors, 0u);
  EXPECT_EQ(normal.warnings, 1u);
  Options strict;
  strict.strict = true;
  const FileReport s = validate_bytes(warned, "w.glb", strict);
  EXPECT_EQ(s.errors, 1u);
  EXPECT_EQ(s.warnings, 0u);
  EXPECT_EQ((Report{{s}, {}, 0}).exit_status(), 1);
}

TEST(Validator, PairsAreCheckedForTheirBasis) {
  Report good;
  good.files = {validate_bytes(format::object_archive_bytes(testing::synthetic_object()), "o.glb"),
                validate_bytes(format::light_archive_bytes(testing::synthetic_light()), "l.glb")};
  check_compatibility(good);
  EXPECT_TRUE(good.compatibility.empty());
  EXPECT_EQ(good.exit_status(), 0);
  Report bad;
  bad.files = {good.files[0],
               validate_bytes(format::light_archive_bytes(testing::synthetic_light(2)), "l2.glb")};
  check_compatibility(bad);
  // Another level of the same basis nests: a note on which modes the table serves, no error.
  ASSERT_EQ(bad.compatibility.size(), 1u);
  EXPECT_EQ(bad.compatibility[0].code, "TRL_COMPAT_LEVELS");
  EXPECT_EQ(bad.compatibility[0].severity, format::Severity::kInfo);
  EXPECT_NE(bad.compatibility[0].message.find("object level 3, light level 2"), std::string::npos)
      << bad.compatibility[0].message;
  EXPECT_EQ(bad.exit_status(), 0);
}

TEST(Validator, JsonReportHasKhronosShape) {
  const std::vector<uint8_t> bytes = format::object_archive_bytes(testing::synthetic_object());
  std::vector<uint8_t> broken = bytes;
  broken[broken.size() - 100] ^= 1;
  Report r;
  r.files = {validate_bytes(broken, "b.glb")};
  const nlohmann::json j = report_json(r);
  EXPECT_EQ(j["exitStatus"], 1);
  const auto& issues = j["files"][0]["issues"];
  EXPECT_EQ(issues["numErrors"], 1);
  const auto& m = issues["messages"][0];
  EXPECT_EQ(m["code"], "TRL_CHECKSUM_MISMATCH");
  EXPECT_EQ(m["severity"], 0);
  EXPECT_TRUE(m["pointer"].get<std::string>().starts_with("/bufferViews/"));
  EXPECT_GT(m["offset"].get<uint64_t>(), 0u);
}

// The tool itself: exit statuses 0, 1, 2, and --json.
std::pair<int, std::string> run_tool(const std::string& args) {
  std::string cmd(1, '"');  // appended piecewise: GCC 12 misreports operator+ here (-Wrestrict)
  cmd.append(TRILLIUM_VALIDATE_TOOL).append("\" ").append(args);
  testing::CommandResult r = testing::run_command(cmd, testing::Stderr::kDiscard);
  return {r.status, std::move(r.out)};
}

TEST(Tool, ExitStatusesAndJson) {
  testing::ScratchDir dir("validate_tool");
  format::write_object_archive(dir / "o.glb", testing::synthetic_object());
  format::write_light_archive(dir / "l.glb", testing::synthetic_light());
  format::write_light_archive(dir / "l2.glb", testing::synthetic_light(2));
  std::vector<uint8_t> bad = testing::read_bytes(dir / "o.glb");
  bad.resize(bad.size() / 2);
  testing::write_bytes(dir / "bad.glb", bad);
  const std::string o = (dir / "o.glb").string(), l = (dir / "l.glb").string();
  EXPECT_EQ(run_tool(o + " " + l).first, 0);
  // Another level of the same basis is an info (TRL_COMPAT_LEVELS), not an error.
  EXPECT_EQ(run_tool(o + " " + (dir / "l2.glb").string()).first, 0);
  EXPECT_EQ(run_tool((dir / "bad.glb").string()).first, 1);
  EXPECT_EQ(run_tool(o + " " + (dir / "missing.glb").string()).first, 2);
  const auto [status, out] = run_tool("--json " + (dir / "bad.glb").string());
  EXPECT_EQ(status, 1);
  const nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_EQ(j["files"][0]["issues"]["messages"][0]["code"], "TRL_GLB_TRUNCATED");
  EXPECT_NE(run_tool("--no-such-flag " + o).first, 0);
  const auto [help_status, help] = run_tool("--help");
  EXPECT_EQ(help_status, 0);
  for (const char* flag : {"--json", "--strict", "--max-findings", "--progress", "--no-checksums",
                           "--max-decoded-bytes", "--max-decompressions", "--max-atlas-texels"}) {
    EXPECT_NE(help.find(flag), std::string::npos) << flag;
  }
  // The resource budget: the valid pair is refused under a small budget, with its code.
  const auto [small_status, small] = run_tool("--json --max-decoded-bytes 1000 " + o);
  EXPECT_EQ(small_status, 1);
  EXPECT_NE(small.find("TRL_LIMIT_DECODED_BYTES"), std::string::npos) << small;
  EXPECT_EQ(run_tool("--max-decompressions 1 " + o).first, 1);
  EXPECT_EQ(run_tool("--max-atlas-texels 10 " + o).first, 1);
  EXPECT_EQ(run_tool("--max-decoded-bytes 100000000 " + o).first, 0);
}

// Every code is sorted, unique and documented in format/spec/README.md.
TEST(Codes, AreSortedUniqueAndDocumented) {
  std::ifstream in(std::string(TRILLIUM_SOURCE_DIR) + "/format/spec/README.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string readme = ss.str();
  const auto codes = format::all_codes();
  for (size_t i = 0; i < codes.size(); ++i) {
    if (i > 0) {
      EXPECT_LT(codes[i - 1].code, codes[i].code);
    }
    std::string quoted(1, '`');
    quoted.append(codes[i].code).append("`");
    EXPECT_NE(readme.find(quoted), std::string::npos)
        << codes[i].code << " is not documented in format/spec/README.md";
  }
}

}  // namespace
}  // namespace trillium::validate
