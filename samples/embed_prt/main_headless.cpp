// embed_prt_headless: the sample's headless twin (EGL, no window): one frame to a PNG.
//   embed_prt_headless PACK.pnb LIGHTING.json OUT.png [--time SECONDS]
#include "embed_prt.h"

#include <penumbra/gl/framebuffer.h>
#include <penumbra/gl/tone_map.h>
#include <penumbra/gl_headless/headless_context.h>

#include <stb_image_write.h>

#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  using namespace penumbra;
  if (argc != 4 && !(argc == 6 && std::string(argv[4]) == "--time")) {
    std::fprintf(stderr, "usage: %s PACK.pnb LIGHTING.json OUT.png [--time SECONDS]\n", argv[0]);
    return 1;
  }
  const double time = argc == 6 ? std::atof(argv[5]) : 0.0;
  auto fail = [](const core::Status& s) {
    std::fprintf(stderr, "embed_prt_headless: %s\n", s.message().c_str());
    return s.exitCode() == 0 ? 4 : s.exitCode();
  };
  auto context = gl::HeadlessContext::create();
  if (!context) return fail(context.status());
  auto prt = sample::EmbedPrt::create(argv[1], argv[2]);
  if (!prt) return fail(prt.status());
  constexpr int kW = 320, kH = 240;
  auto fb = gl::Framebuffer::create(kW, kH);
  if (!fb) return fail(fb.status());
  fb->clear(glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
  if (auto s = prt->drawFrame(time, double(kW) / kH); !s) return fail(s);
  const gl::RgbaImage image = fb->readColor();
  int lit = 0;  // pixels the objects cover (the clear colour is exactly 0)
  for (int i = 0; i < kW * kH; ++i) lit += image.rgba[std::size_t(i) * 4] != 0.0f;
  const auto srgb = gl::toneMapToSrgb8(image, {});
  if (!stbi_write_png(argv[3], kW, kH, 3, srgb.data(), kW * 3))
    return fail(core::Status::io(std::string(argv[3]) + ": cannot write the PNG"));
  std::printf("embed_prt_headless: %s, %d of %d pixels lit -> %s\n", context->describe().c_str(),
              lit, kW * kH, argv[3]);
  return lit > 0 ? 0 : fail(core::Status::internal("nothing was drawn"));
}
