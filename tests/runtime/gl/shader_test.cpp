// Shader sources: #include expansion, the line map, error messages "<file>:<line>: <message>",
// and the embedded shaders/ folder.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "runtime/gl/program.h"
#include "runtime/gl/resources.h"
#include "runtime/gl/shader_library.h"
#include "tests/runtime/gl/gl_test_context.h"

namespace trillium::gl {
namespace {

using testing::GlTest;

ShaderLibrary test_library() {
  ShaderLibrary lib;
  lib.add("main.comp.glsl",
          "// a comment before the version line\n"
          "#version 450 core\n"
          "#include \"a.glsl\"   // trailing comment\n"
          "#include \"b.glsl\"\n"
          "layout(local_size_x = 1) in;\n"
          "layout(std430, binding = 0) buffer Out { float result[]; };\n"
          "void main() { result[0] = a_value() + b_value() + float(SCALE); }\n");
  lib.add("a.glsl",
          "#include \"b.glsl\"\n"
          "float a_value() { return 2.0 * b_value(); }\n");
  lib.add("b.glsl",
          "// b: line 1\n"
          "// b: line 2\n"
          "float b_value() { return B_VALUE; }\n");
  return lib;
}

TEST(ShaderLibrary, ExpandsIncludesOnceWithVersionAndDefinesFirst) {
  const ShaderLibrary lib = test_library();
  const Define defines[] = {{"SCALE", "10"}, {"B_VALUE", "1.5"}};
  const ExpandedSource src = lib.expand("main.comp.glsl", defines);
  std::istringstream in(src.text);
  std::string first, second, third;
  std::getline(in, first);
  std::getline(in, second);
  std::getline(in, third);
  EXPECT_EQ(first, "#version 450 core");
  EXPECT_EQ(second, "#define SCALE 10");
  EXPECT_EQ(third, "#define B_VALUE 1.5");
  // b.glsl is included twice (by a.glsl and main) but expanded once, before a.glsl's body.
  size_t count = 0;
  for (size_t p = src.text.find("float b_value()"); p != std::string::npos;
       p = src.text.find("float b_value()", p + 1)) {
    ++count;
  }
  EXPECT_EQ(count, 1u);
  EXPECT_LT(src.text.find("float b_value()"), src.text.find("float a_value()"));
  // Every line maps back: find b.glsl's third line and a.glsl's second.
  bool saw_b3 = false, saw_a2 = false, saw_main7 = false;
  for (size_t n = 1; n <= src.lines.size(); ++n) {
    const std::string loc = src.location(static_cast<int>(n));
    saw_b3 = saw_b3 || loc == "b.glsl:3";
    saw_a2 = saw_a2 || loc == "a.glsl:2";
    saw_main7 = saw_main7 || loc == "main.comp.glsl:7";
  }
  EXPECT_TRUE(saw_b3 && saw_a2 && saw_main7);
}

TEST(ShaderLibrary, LeavesAngleIncludesOfSharedHeadersToThePreprocessor) {
  ShaderLibrary lib;
  lib.add("shared.h", "#ifdef __cplusplus\n#include <cstdint>\n#endif\n");
  lib.add("m.glsl", "#version 450\n#include \"shared.h\"\n");
  const ExpandedSource src = lib.expand("m.glsl");
  EXPECT_NE(src.text.find("#include <cstdint>"), std::string::npos);
}

TEST(ShaderLibrary, InsertsAVersionWhenTheMainFileHasNone) {
  ShaderLibrary lib;
  lib.add("x.glsl", "void main() {}\n");
  const ExpandedSource src = lib.expand("x.glsl");
  EXPECT_EQ(src.text.rfind("#version 450 core\n", 0), 0u);
  EXPECT_EQ(src.location(2), "x.glsl:1");
}

TEST(ShaderLibrary, RejectsMissingIncludesCyclesAndStrayVersions) {
  ShaderLibrary lib;
  lib.add("missing.glsl", "#version 450\n\n#include \"nope.glsl\"\n");
  lib.add("c1.glsl", "#include \"c2.glsl\"\n");
  lib.add("c2.glsl", "// two\n#include \"c1.glsl\"\n");
  lib.add("cycle.glsl", "#version 450\n#include \"c1.glsl\"\n");
  lib.add("v.glsl", "#version 450\n");
  lib.add("stray.glsl", "#version 450\n#include \"v.glsl\"\n");
  lib.add("bad.glsl", "#version 450\n#include angle.glsl\n");
  auto message = [&](const char* file) {
    try {
      lib.expand(file);
    } catch (const GlError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(message("missing.glsl").rfind("missing.glsl:3: cannot include \"nope.glsl\"", 0), 0u)
      << message("missing.glsl");
  EXPECT_EQ(message("cycle.glsl").rfind("c2.glsl:2: #include \"c1.glsl\" forms a cycle", 0), 0u)
      << message("cycle.glsl");
  EXPECT_EQ(message("stray.glsl").rfind("v.glsl:1: #version", 0), 0u) << message("stray.glsl");
  EXPECT_EQ(message("bad.glsl").rfind("bad.glsl:2: malformed #include", 0), 0u)
      << message("bad.glsl");
  EXPECT_THROW(lib.expand("unknown.glsl"), GlError);
}

TEST(ShaderLibrary, TranslatesTheLogFormatsOfMesaNvidiaAndOthers) {
  ShaderLibrary lib = test_library();
  const Define defines[] = {{"SCALE", "1"}, {"B_VALUE", "1.0"}};
  const ExpandedSource src = lib.expand("main.comp.glsl", defines);
  int b3 = 0;
  for (size_t n = 1; n <= src.lines.size(); ++n) {
    if (src.location(static_cast<int>(n)) == "b.glsl:3") b3 = static_cast<int>(n);
  }
  ASSERT_GT(b3, 0);
  const std::string l = std::to_string(b3);
  EXPECT_EQ(src.translate_log("0:" + l + "(12): error: `x' undeclared\n"),
            "b.glsl:3: error: `x' undeclared");
  EXPECT_EQ(src.translate_log("0(" + l + ") : error C1008: undefined variable \"x\""),
            "b.glsl:3: error C1008: undefined variable \"x\"");
  EXPECT_EQ(src.translate_log("ERROR: 0:" + l + ": 'x' : undeclared identifier"),
            "b.glsl:3: error: 'x' : undeclared identifier");
  EXPECT_EQ(src.translate_log("something else"), "something else");
}

TEST_F(GlTest, CompilesAndRunsAnIncludingProgram) {
  const ShaderLibrary lib = test_library();
  const Define defines[] = {{"SCALE", "10"}, {"B_VALUE", "1.5"}};
  Program p = Program::compute(lib, "main.comp.glsl", defines);
  EXPECT_EQ(p.local_size()[0], 1);
  Buffer out(4, GL_DYNAMIC_STORAGE_BIT);
  out.bind_storage(0);
  p.dispatch(1);
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  EXPECT_EQ(out.read_all<float>()[0], 2.0f * 1.5f + 1.5f + 10.0f);
}

TEST_F(GlTest, CompileErrorsNameTheIncludedFileAndLine) {
  ShaderLibrary lib = test_library();
  // Line 3 of b.glsl uses an undeclared name; it is included through a.glsl.
  lib.add("b.glsl", "// b: line 1\n// b: line 2\nfloat b_value() { return undeclared_name; }\n");
  const Define defines[] = {{"SCALE", "1"}};
  try {
    Program::compute(lib, "main.comp.glsl", defines);
    FAIL() << "compiled";
  } catch (const ShaderError& e) {
    ASSERT_FALSE(e.messages().empty()) << e.what();
    EXPECT_EQ(e.messages()[0].rfind("b.glsl:3: ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("main.comp.glsl (compute): compile failed"),
              std::string::npos)
        << e.what();
  }
}

TEST(BuiltinShaders, EmbedTheShadersFolderAsItIsOnDisk) {
  const ShaderLibrary& lib = ShaderLibrary::builtin();
  const std::filesystem::path dir = std::filesystem::path(TRILLIUM_SOURCE_DIR) / "shaders";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".glsl" && ext != ".h") continue;
    ++files;
    const std::string name = entry.path().filename().string();
    ASSERT_TRUE(lib.contains(name)) << name << " is not embedded (re-run cmake?)";
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(lib.source(name), text.str()) << name << " is embedded out of date";
  }
  EXPECT_EQ(static_cast<size_t>(files), lib.names().size());
  for (const char* must : {"gpu_layout.h", "triple_product.glsl", "sparse_set.glsl",
                           "octahedral_map.glsl", "basis_numbering.glsl"}) {
    EXPECT_TRUE(lib.contains(must)) << must;
  }
}

}  // namespace
}  // namespace trillium::gl
