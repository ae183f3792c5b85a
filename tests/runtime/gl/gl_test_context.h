// A headless OpenGL 4.5 context shared by the tests of one binary, and a fixture that fails a
// test on any GL error it left behind (debug output records every error; see runtime/gl/error.h).
#pragma once

#include <gtest/gtest.h>

#include "runtime/gl/context.h"
#include "runtime/gl/error.h"

namespace trillium::gl::testing {

// Created on first use and kept for the life of the process (GL objects in static storage may
// outlive main's return; the driver tears the context down at exit).
inline Context& shared_context() {
  static Context* context = create_headless_context().release();
  context->make_current();
  return *context;
}

class GlTest : public ::testing::Test {
 protected:
  void SetUp() override { shared_context(); }
  void TearDown() override { EXPECT_EQ(take_errors(), "") << "GL errors left by the test"; }
};

}  // namespace trillium::gl::testing
