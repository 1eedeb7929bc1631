// game_loop_headless: the game loop's headless twin (EGL, no window) for CI and for comparing
// with penumbra-render and the editor. Runs N frames at 30 Hz of simulated time (the sky turning
// 15° a second, or fixed at --rotate-y), writes the last frame as a PNG (tone curve ACES, 0 EV:
// penumbra-render's defaults) and prints each drawable's path in that frame.
//   game_loop_headless SCENE OUT.png [--environment NAME] [--environment-pack ENV.pnb]
//                      [--frames N] [--rotate-y DEG] [--width W] [--height H]
#include "game_loop.h"

#include <penumbra/gl/framebuffer.h>
#include <penumbra/gl/tone_map.h>
#include <penumbra/gl_headless/headless_context.h>

#define STB_IMAGE_WRITE_IMPLEMENTATION  // this program is its only user
#include <stb_image_write.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

int fail(const penumbra::core::Status& s) {
  std::fprintf(stderr, "game_loop_headless: %s\n", s.message().c_str());
  return s.exitCode() == 0 ? 4 : s.exitCode();
}

}  // namespace

int main(int argc, char** argv) {
  std::string environment, environmentPack;
  long frames = 30;
  int width = 320, height = 240;
  double rotateY = NAN;
  bool ok = argc >= 3 && argc % 2 == 1;
  for (int i = 3; ok && i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--environment") {
      environment = value;
    } else if (flag == "--environment-pack") {
      environmentPack = value;
    } else if (flag == "--frames") {
      frames = std::atol(value.c_str());
    } else if (flag == "--rotate-y") {
      rotateY = std::atof(value.c_str());
    } else if (flag == "--width") {
      width = std::atoi(value.c_str());
    } else if (flag == "--height") {
      height = std::atoi(value.c_str());
    } else {
      ok = false;
    }
  }
  if (!ok || frames < 1 || width < 1 || height < 1 || width > 8192 || height > 8192) {
    std::fprintf(stderr,
                 "usage: game_loop_headless SCENE OUT.png [--environment NAME] "
                 "[--environment-pack ENV.pnb] [--frames N>=1] [--rotate-y DEG] [--width W] "
                 "[--height H]\n");
    return 1;
  }
  auto context = penumbra::gl::HeadlessContext::create();
  if (!context) return fail(context.status());
  auto game = sample::GameLoop::create(argv[1], environment, environmentPack);
  if (!game) return fail(game.status());
  auto target = penumbra::gl::Framebuffer::create(width, height);
  if (!target) return fail(target.status());
  for (long f = 0; f < frames; ++f) {
    target->clear(glm::vec4(0.18f, 0.18f, 0.18f, 1.0f));
    const double sky = std::isnan(rotateY) ? 15.0 * double(f) / 30.0 : rotateY;
    const penumbra::core::Status status = game->frame(sky, width, height);
    if (!status) return fail(status);
  }
  const penumbra::gl::RgbaImage image = target->readColor();
  const auto srgb = penumbra::gl::toneMapToSrgb8(image, {});
  if (!stbi_write_png(argv[2], width, height, 3, srgb.data(), width * 3))
    return fail(penumbra::core::Status::io(std::string(argv[2]) + ": cannot write the PNG"));
  const penumbra::scene::Scene& scene = game->scene();
  std::printf("game_loop_headless: %s; environment %s; %ld frames -> %s\n",
              context->describe().c_str(), scene.currentEnvironment().c_str(), frames, argv[2]);
  for (std::size_t i = 0; i < scene.drawableCount(); ++i) {
    const penumbra::scene::DrawableInfo& d = scene.drawable(i);
    const long detail = d.path == penumbra::scene::DrawnPath::kWavelet ? long(d.terms) : d.shOrder;
    std::printf("  %-12s %-10s %-5ld %s\n", d.name.c_str(), penumbra::scene::drawnPathName(d.path),
                detail, d.decision.reason.c_str());
  }
  return 0;
}
