// The program wrapper's failure messages: a broken shader must say which file, which line and why.
#include "gl_test_context.h"

#include <penumbra/gl/program.h>

namespace penumbra {
namespace {

using GlProgramTest = test::GlTest;

const char* kVertex = R"(#version 330 core
layout(location = 0) in vec3 aPosition;
out vec3 vColor;
void main() { vColor = aPosition; gl_Position = vec4(aPosition, 1.0); }
)";

TEST_F(GlProgramTest, LinksValidProgram) {
  auto p = gl::Program::link("ok", {{gl::ShaderStage::kVertex, "ok.vert", kVertex},
                                    {gl::ShaderStage::kFragment, "ok.frag",
                                     "#version 330 core\nin vec3 vColor;\nout vec4 c;\n"
                                     "uniform float uGain;\n"
                                     "void main() { c = vec4(uGain * vColor, 1.0); }\n"}});
  ASSERT_TRUE(p) << p.status().message();
  EXPECT_NE(p->id(), 0u);
  EXPECT_GE(p->uniformLocation("uGain"), 0);
  EXPECT_EQ(p->uniformLocation("uMissing"), -1);
}

TEST_F(GlProgramTest, CompileErrorNamesFileLineAndSource) {
  const char* broken =
      "#version 330 core\n"
      "out vec4 c;\n"
      "void main() { c = vec4(undefinedThing, 1.0); }\n";
  auto p =
      gl::Program::link("broken program", {{gl::ShaderStage::kVertex, "ok.vert", kVertex},
                                           {gl::ShaderStage::kFragment, "broken.frag", broken}});
  ASSERT_FALSE(p);
  const std::string m = p.status().message();
  std::cout << m << "\n";
  EXPECT_EQ(p.status().errorClass(), core::ErrorClass::kInvalidInput);
  EXPECT_NE(m.find("broken program"), std::string::npos) << m;
  EXPECT_NE(m.find("fragment shader 'broken.frag' failed to compile"), std::string::npos) << m;
  EXPECT_NE(m.find("undefinedThing"), std::string::npos) << m;
  // The offending line quoted from the source, found through the log's line number.
  EXPECT_NE(m.find("line 3: void main() { c = vec4(undefinedThing, 1.0); }"), std::string::npos)
      << m;
}

TEST_F(GlProgramTest, LinkErrorIsReported) {
  // Declared, called, never defined in any shader object of the stage: only the linker sees it.
  const char* frag =
      "#version 330 core\nin vec3 vColor;\nout vec4 c;\nvec3 missingFunction(vec3 x);\n"
      "void main() { c = vec4(missingFunction(vColor), 1.0); }\n";
  auto p = gl::Program::link("mismatch", {{gl::ShaderStage::kVertex, "ok.vert", kVertex},
                                          {gl::ShaderStage::kFragment, "mismatch.frag", frag}});
  ASSERT_FALSE(p);
  const std::string m = p.status().message();
  std::cout << m << "\n";
  EXPECT_EQ(p.status().errorClass(), core::ErrorClass::kInvalidInput);
  EXPECT_NE(m.find("GL program 'mismatch' (ok.vert, mismatch.frag) failed to link"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("missingFunction"), std::string::npos) << m;
}

}  // namespace
}  // namespace penumbra
