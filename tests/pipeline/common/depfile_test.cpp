// Depfiles (pipeline/common/depfile.h): the rule's syntax and escaping as GCC's -MD writes them,
// which Ninja and Make read.
#include "pipeline/common/depfile.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace trillium::pipeline {
namespace {

TEST(Depfile, OneRuleWithEveryInput) {
  EXPECT_EQ(depfile_rule("out/obj.glb", {"/a/scene.json", "/a/mesh.obj"}),
            "out/obj.glb: \\\n  /a/scene.json \\\n  /a/mesh.obj\n");
  EXPECT_EQ(depfile_rule("light.glb", {}), "light.glb:\n");
}

TEST(Depfile, SpacesHashesAndDollarsAreEscaped) {
  EXPECT_EQ(depfile_rule("o.glb", {"/my assets/#1 $x.obj"}),
            "o.glb: \\\n  /my\\ assets/\\#1\\ $$x.obj\n");
  EXPECT_THROW(depfile_rule("o.glb", {"/a\nb.obj"}), std::invalid_argument);
}

TEST(Depfile, WrittenWhole) {
  const std::filesystem::path f = std::filesystem::path(::testing::TempDir()) / "rule.d";
  write_depfile(f, "o.glb", {"/s.json"});
  std::ifstream in(f);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  EXPECT_EQ(text, "o.glb: \\\n  /s.json\n");
  std::filesystem::remove(f);
}

}  // namespace
}  // namespace trillium::pipeline
