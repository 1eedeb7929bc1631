// Shared set-up for GL tests: a headless EGL context per test. Under CI (env CI=true) a missing
// context FAILS the test; elsewhere it is skipped with the reason, so a machine without EGL still
// runs the rest of the suite.
#pragma once

#include <penumbra/gl/draw_state.h>
#include <penumbra/gl_headless/headless_context.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <iostream>
#include <optional>

namespace penumbra::test {

inline bool ciRequiresGl() {
  const char* ci = std::getenv("CI");
  return ci && (std::strcmp(ci, "true") == 0 || std::strcmp(ci, "1") == 0);
}

class GlTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto ctx = gl::HeadlessContext::create();
    if (!ctx) {
      if (ciRequiresGl()) {
        FAIL() << "CI=true but no OpenGL context: " << ctx.status().message();
      }
      GTEST_SKIP() << "no OpenGL context (set CI=true to make this a failure): "
                   << ctx.status().message();
    }
    context_.emplace(std::move(ctx.value()));
    static bool printed = false;
    if (!printed) {
      std::cout << "[ gl ] " << context_->describe() << "\n";
      printed = true;
    }
  }
  void TearDown() override { context_.reset(); }

  std::optional<gl::HeadlessContext> context_;
};

// For tests that draw scene geometry: the opaque draw state a scene pass sets (gl/draw_state.h;
// the shading classes leave it to their caller).
class GlDrawTest : public GlTest {
 protected:
  void SetUp() override {
    GlTest::SetUp();
    if (context_) gl::applyDrawState(gl::kOpaqueState);
  }
};

}  // namespace penumbra::test
