// Headless contexts: version, compute support, the debug-output error path.
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "runtime/gl/context.h"
#include "runtime/gl/error.h"
#include "runtime/gl/resources.h"
#include "tests/runtime/gl/gl_test_context.h"

namespace trillium::gl {
namespace {

using testing::GlTest;

TEST_F(GlTest, HeadlessContextIsGl45CoreWithComputeShaders) {
  const ContextInfo& info = testing::shared_context().info();
  RecordProperty("gl_device", info.summary());
  std::printf("GL device: %s\n", info.summary().c_str());
  EXPECT_GE(info.major * 10 + info.minor, 45) << info.version;
  EXPECT_TRUE(info.platform == "egl-device" || info.platform == "egl-surfaceless") << info.platform;
  EXPECT_GE(info.max_compute_invocations, 128);
  EXPECT_GE(info.max_compute_group_size[0], 128);
  // The triple-product shaders use 5 storage blocks (basis nodes, lookup, roots, V, rho) plus
  // the including shader's own; GL 4.5 guarantees 8 per stage.
  EXPECT_GE(info.max_compute_ssbo_blocks, 8);
  EXPECT_GE(info.max_fragment_ssbo_blocks, 8);
  EXPECT_GT(info.timer_query_bits, 0);
  GLint flags = 0;
  glGetIntegerv(GL_CONTEXT_FLAGS, &flags);
  EXPECT_TRUE(flags & GL_CONTEXT_FLAG_DEBUG_BIT) << "not a debug context";
  GLint profile = 0;
  glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
  EXPECT_TRUE(profile & GL_CONTEXT_CORE_PROFILE_BIT);
}

TEST_F(GlTest, EachEglPlatformGivesAContextWhereAvailable) {
  // Both platforms exist on Mesa; a driver with only one (NVIDIA: device) skips the other.
  for (const char* platform : {"surfaceless", "device"}) {
    setenv("TRILLIUM_EGL_PLATFORM", platform, 1);
    try {
      auto ctx = create_headless_context();
      EXPECT_EQ(ctx->info().platform, std::string("egl-") + platform);
      EXPECT_GE(ctx->info().major * 10 + ctx->info().minor, 45);
    } catch (const GlError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(std::string(platform) == "device" ? "device" : "surfaceless"),
                std::string::npos)
          << what;
      std::printf("%s platform unavailable: %s\n", platform, what.c_str());
    }
    unsetenv("TRILLIUM_EGL_PLATFORM");
  }
  testing::shared_context().make_current();
}

TEST_F(GlTest, UnknownPlatformNameIsRejected) {
  setenv("TRILLIUM_EGL_PLATFORM", "wayland", 1);
  EXPECT_THROW(create_headless_context(), GlError);
  unsetenv("TRILLIUM_EGL_PLATFORM");
}

TEST_F(GlTest, GlErrorsAreRecordedAndThrownWithTheDriversMessage) {
  GLuint bogus = 0x7fff0001u;  // never generated
  glBindBuffer(GL_ARRAY_BUFFER, bogus);
  try {
    check("binding a bogus buffer");
    FAIL() << "no GlError";
  } catch (const GlError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("binding a bogus buffer: ", 0), 0u) << what;
    EXPECT_NE(what.find("error"), std::string::npos) << what;
  }
  EXPECT_EQ(take_errors(), "") << "check() must clear what it threw";
}

TEST_F(GlTest, HelpersThrowAtTheFailingCall) {
  Buffer b(64, 0);  // no GL_DYNAMIC_STORAGE_BIT
  const char data[16] = {};
  EXPECT_THROW(b.write(0, data, sizeof(data)), GlError);
  EXPECT_THROW(b.read(60, const_cast<char*>(data), 8), GlError);  // outside
  // An invalid texture size is a GL error reported by the driver, thrown by the helper.
  EXPECT_THROW(Texture2D(1 << 20, 4, GL_RGBA8), GlError);
}

TEST_F(GlTest, CustomHandlerSeesEveryMessage) {
  int errors = 0;
  set_debug_handler([&](const DebugMessage& m) {
    if (m.is_error()) ++errors;
  });
  glBindBuffer(GL_ARRAY_BUFFER, 0x7fff0002u);
  set_debug_handler(nullptr);
  EXPECT_EQ(errors, 1);
  take_errors();  // the bare glGetError code
}

}  // namespace
}  // namespace trillium::gl
