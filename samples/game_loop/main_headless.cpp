// game_loop_headless: the game loop's headless twin (EGL, no window) for CI. Runs N frames at 30 Hz
// of simulated time, writes the last one as a PNG and prints each part's path in that frame.
//   game_loop_headless OUT_DIR OUT.png [--env NAME] [--frames N]
#include "game_loop.h"

#include <penumbra/gl/framebuffer.h>
#include <penumbra/gl/tone_map.h>
#include <penumbra/gl_headless/headless_context.h>

#include <stb_image_write.h>

#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  using namespace penumbra;
  std::string env;
  long frames = 30;
  bool ok = argc >= 3 && argc % 2 == 1;
  for (int i = 3; ok && i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--env")
      env = argv[i + 1];
    else if (flag == "--frames")
      frames = std::atol(argv[i + 1]);
    else
      ok = false;
  }
  if (!ok || frames < 1) {
    std::fprintf(stderr, "usage: %s OUT_DIR OUT.png [--env NAME] [--frames N>=1]\n", argv[0]);
    return 1;
  }
  auto fail = [](const core::Status& s) {
    std::fprintf(stderr, "game_loop_headless: %s\n", s.message().c_str());
    return s.exitCode() == 0 ? 4 : s.exitCode();
  };
  auto context = gl::HeadlessContext::create();
  if (!context) return fail(context.status());
  auto game = sample::GameLoop::create(argv[1], env);
  if (!game) return fail(game.status());
  constexpr int kW = 320, kH = 240;
  auto fb = gl::Framebuffer::create(kW, kH);
  if (!fb) return fail(fb.status());
  for (long f = 0; f < frames; ++f) {
    fb->clear(glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
    if (auto s = (*game)->frame(double(f) / 30.0, double(kW) / kH, kH); !s) return fail(s);
  }
  const gl::RgbaImage image = fb->readColor();
  int lit = 0;  // pixels the objects cover (the clear colour is exactly 0)
  for (int i = 0; i < kW * kH; ++i) lit += image.rgba[std::size_t(i) * 4] != 0.0f;
  const auto srgb = gl::toneMapToSrgb8(image, {});
  if (!stbi_write_png(argv[2], kW, kH, 3, srgb.data(), kW * 3))
    return fail(core::Status::io(std::string(argv[2]) + ": cannot write the PNG"));
  const sample::GameLoop& g = **game;
  std::printf("game_loop_headless: %s; environment %s; %ld frames; %d of %d pixels lit -> %s\n",
              context->describe().c_str(),
              env.empty() ? g.scene.environment(0).name.c_str() : env.c_str(), frames, lit, kW * kH,
              argv[2]);
  for (const auto& p : g.parts)
    std::printf("  %-10s %-8s %s\n", p->part->name.c_str(), lightingPathName(p->state.last.path),
                p->state.last.reason.c_str());
  return lit > 0 ? 0 : fail(core::Status::internal("nothing was drawn"));
}
