// Linked with libdraco.so ahead of libtinygltf (see CMakeLists.txt; the Draco call below keeps
// libdraco.so needed, as a library that uses Draco would), tinygltf's names bind to Draco's
// bundled copy. The glTF import must say so instead of running the wrong build.
#include <draco/compression/decode.h>

#include <cstdio>
#include <fstream>

#include "tests/pipeline/import/import_test_util.h"

namespace trillium::pipeline {
namespace {

using LinkGuard = testing::Scratch;

TEST_F(LinkGuard, DracosTinyGltfIsDetected) {
  draco::DecoderBuffer junk;
  junk.Init("junk", 4);
  EXPECT_FALSE(draco::Decoder().DecodeMeshFromBuffer(&junk).ok());
  std::ofstream(dir_ / "m.gltf") << R"({"asset": {"version": "2.0"}})";
  const std::string msg =
      testing::error_of([&] { import_scene(scene::load_scene(dir_ / "m.gltf")); });
  EXPECT_NE(msg.find("TinyGLTF is bound to"), std::string::npos) << msg;
  EXPECT_NE(msg.find("libdraco"), std::string::npos) << msg;
  std::printf("%s\n", msg.c_str());
}

}  // namespace
}  // namespace trillium::pipeline
