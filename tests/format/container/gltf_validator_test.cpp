// Khronos' glTF-Validator (npm gltf-validator) on the archives the writer produces: no errors,
// no warnings, and only the informational messages format/spec/README.md documents. The
// validator is found through TRILLIUM_GLTF_VALIDATOR_DIR (environment, else the CMake cache
// variable of the same name); its absence is a failure, not a skip.
#include <cstdio>
#include <cstdlib>
#include <set>

#include <gtest/gtest.h>

#include "format/container/archive_io.h"
#include "tests/format/container/synthetic_archive.h"
#include "tests/format/container/test_support.h"
#include "tests/support/run_command.h"

namespace trillium::format {
namespace {

std::filesystem::path validator_dir() {
  if (const char* env = std::getenv("TRILLIUM_GLTF_VALIDATOR_DIR"); env && *env) return env;
  return TRILLIUM_GLTF_VALIDATOR_DIR;
}

// The only messages a Trillium archive may get (README.md, "glTF-Validator").
const std::set<std::string> kDocumented = {"UNSUPPORTED_EXTENSION", "UNUSED_OBJECT",
                                           "UNUSED_MESH_TANGENT"};

nlohmann::json run_validator(const std::filesystem::path& file) {
  const std::string cmd = "node \"" TRILLIUM_SOURCE_DIR
                          "/tests/format/container/run_gltf_validator.js\" \"" +
                          validator_dir().string() + "\" \"" + file.string() + "\"";
  const testing::CommandResult r = testing::run_command(cmd, testing::Stderr::kInherit);
  EXPECT_TRUE(r.ran);
  const std::string& out = r.out;
  EXPECT_EQ(r.status, 0) << "gltf-validator did not run (" << cmd
                         << "); install it with\n  npm install --prefix " << validator_dir()
                         << " gltf-validator@2.0.0-dev.3.10\n(./run setup does this)";
  return out.empty() ? nlohmann::json() : nlohmann::json::parse(out, nullptr, false);
}

void expect_clean(const std::filesystem::path& file) {
  const nlohmann::json report = run_validator(file);
  ASSERT_TRUE(report.is_object()) << file;
  const auto& issues = report["issues"];
  EXPECT_EQ(issues["numErrors"], 0) << report.dump(1);
  EXPECT_EQ(issues["numWarnings"], 0) << report.dump(1);
  std::map<std::string, int> seen;
  for (const auto& m : issues["messages"]) {
    const std::string code = m["code"];
    ++seen[code];
    EXPECT_TRUE(kDocumented.count(code)) << file << ": undocumented message " << m.dump();
  }
  std::printf("gltf-validator %s on %s: %d errors, %d warnings, %d infos, %d hints:",
              report["validatorVersion"].get<std::string>().c_str(), file.filename().c_str(),
              issues["numErrors"].get<int>(), issues["numWarnings"].get<int>(),
              issues["numInfos"].get<int>(), issues["numHints"].get<int>());
  for (const auto& [code, n] : seen) std::printf(" %s x%d", code.c_str(), n);
  std::printf("\n");
  // Keep the report beside the build for the record.
  std::FILE* f = std::fopen((file.string() + ".gltf-validator.json").c_str(), "w");
  if (f) {
    std::fputs(report.dump(2).c_str(), f);
    std::fclose(f);
  }
}

TEST(GltfValidator, ArchivesHaveNoErrorsAndOnlyDocumentedMessages) {
  ASSERT_TRUE(
      std::filesystem::exists(validator_dir() / "node_modules" / "gltf-validator" / "package.json"))
      << "gltf-validator is not installed in " << validator_dir()
      << "; run ./run setup or: npm install --prefix " << validator_dir()
      << " gltf-validator@2.0.0-dev.3.10";
  const std::filesystem::path dir =
      std::filesystem::path(TRILLIUM_BINARY_DIR) / "tests" / "gltf_validator";
  std::filesystem::create_directories(dir);
  write_object_archive(dir / "object.glb", testing::synthetic_object());
  WriteOptions raw;
  raw.lossless = false;
  testing::SyntheticOptions big;
  big.level = 4;
  big.atlas_size = 32;
  write_object_archive(dir / "object_level4_raw.glb", testing::synthetic_object(big), raw);
  write_light_archive(dir / "light.glb", testing::synthetic_light());
  ObjectArchive empty;
  empty.basis = BasisId::current(1);
  write_object_archive(dir / "object_empty.glb", empty);
  for (const char* f : {"object.glb", "object_level4_raw.glb", "light.glb", "object_empty.glb"}) {
    expect_clean(dir / f);
  }
}

}  // namespace
}  // namespace trillium::format
