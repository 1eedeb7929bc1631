// samples/game_loop: a game loop on a `penumbra-bake scene` output, shared by the GLFW window and
// its headless twin. Each frame the map turns and PathChooser picks each part's path: SH PRT on the
// GPU (Sloan et al. 2002) or, for heroes, wavelets relit on the CPU (Ng et al. 2003).
#pragma once

#include <penumbra/bake/env_loader.h>
#include <penumbra/gl/prt_shading.h>
#include <penumbra/gl/vertex_color_shading.h>
#include <penumbra/runtime/baked_scene.h>
#include <penumbra/runtime/path_choice.h>
#include <penumbra/runtime/wavelet_relight.h>
#include <glm/gtc/matrix_transform.hpp>

namespace penumbra::sample {
using namespace runtime;
struct Part {
  const BakedObject* object;
  const BakedPart* part;
  core::Expected<gl::PrtMeshBuffers> sh = core::Status::ok();
  core::WaveletTransport transport{};  // heroes: read by the relighter, summarised in info
  WaveletObjectInfo info{};
  std::unique_ptr<WaveletRelighter> relighter{};
  std::optional<gl::StreamedColorMesh> colors{};
  ObjectCapabilities caps{};
  PathState state{};  // the chooser's hysteresis
};

struct GameLoop {
  BakedScene scene;
  Lighting lighting;  // the map's radiance SH, unturned
  core::EnvironmentMap map, turned;
  gl::PrtShading prt;
  gl::VertexColorShading vertexColors;
  PathChooser chooser;
  std::vector<std::unique_ptr<Part>> parts{};  // stable: caps.wavelet → info, relighter → transport
  std::optional<LightingSpectrum> spectrum{};
  LightingSpectrumOptions options{};  // waveletFaceSize: the heroes'
  glm::dmat3 turn{1.0};
  int step = -1;

  // `dir`: penumbra-bake scene's OUT_DIR, `env`: a map's name or empty (the first). Needs a current
  // OpenGL 3.3 core context. Irradiance-only (mesh) objects are not drawn.
  static core::Expected<std::unique_ptr<GameLoop>> create(const std::string& dir, std::string env) {
    auto scene = BakedScene::open(dir);
    if (!scene) return scene.status();
    const auto e = env.empty() ? std::optional<std::size_t>(0) : scene->findEnvironment(env);
    if (!e) return core::Status::usage(dir + ": the scene has no environment '" + env + "'");
    const BakedEnvironment& be = scene->environment(*e);
    auto li = Lighting::Builder().radiance(be.order, be.radiance).build();
    auto map = bake::loadEnvironment(be.source, {{}, false, true});
    auto prt = gl::PrtShading::create();
    auto vc = gl::VertexColorShading::create();
    auto pc = PathChooser::Builder().config({0.05}).build();  // 5% error budget
    for (core::Status st : {li.status(), map.status(), prt.status(), vc.status(), pc.status()})
      if (!st) return st;
    std::unique_ptr<GameLoop> g(
        new GameLoop{std::move(*scene), *li, *map, *map, std::move(*prt), std::move(*vc), *pc});
    for (const BakedObject& o : g->scene.objects())
      for (std::size_t k = 0; !o.meshOnly() && k < o.parts.size(); ++k) {
        Part& p = *g->parts.emplace_back(new Part{&o, &o.parts[k]});
        const PrtObject data = g->scene.partData(o, o.parts[k]);
        if (data.order && !(p.sh = gl::PrtMeshBuffers::create(data))) return p.sh.status();
        p.caps.maxShOrder = data.order, p.caps.vertices = data.vertexCount();
        if (!o.wavelet) continue;
        p.transport = o.wavelet.pack->view().copyWaveletTransport(o.parts[k].wavelet);
        p.info = describeWaveletTransport(p.transport), p.caps.wavelet = &p.info;
        p.relighter = std::make_unique<WaveletRelighter>(p.transport);
        auto mesh = gl::StreamedColorMesh::create(data.positions, data.indices);
        if (!mesh) return mesh.status();
        p.colors = std::move(*mesh), g->options.waveletFaceSize = p.info.faceSize;
      }
    return g;
  }

  // One frame at `seconds` into the bound framebuffer (linear radiance), `height` pixels high.
  core::Status frame(double seconds, double aspect, int height) {
    if (const int s = int(seconds * 2) % 32; s != step) {  // a 1/32 turn twice a second
      const int w = map.equirect.width, shift = s * w / 32;
      for (int y = 0; y < map.equirect.height; ++y)  // a column shift: an exact turn about +Y
        for (int x = 0; x < w; ++x)
          turned.equirect.set(x, y, map.equirect.at((x - shift + w) % w, y));
      auto sp = LightingSpectrum::compute(turned, options);  // what chooser and relighter see
      if (!sp) return sp.status();
      spectrum = std::move(*sp), step = s;
      turn = glm::dmat3(glm::rotate(glm::dmat4(1), -2 * M_PI * shift / w, {0, 1, 0}));
      for (auto& p : parts)
        if (p->relighter) p->relighter->setLightingWavelets(spectrum->wavelets());
    }
    const glm::dvec3 centre = 0.5 * (scene.worldMin() + scene.worldMax());
    const double radius = 0.5 * glm::length(scene.worldMax() - scene.worldMin());
    const glm::dvec3 eye = centre + radius * glm::dvec3(0, 0.5, 2.5);
    const glm::dmat4 view = glm::lookAt(eye, centre, {0, 1, 0});
    const glm::dmat4 proj = glm::perspective(0.7, aspect, 0.05 * radius, 10 * radius);  // 40°
    prt.setCamera(view, proj), vertexColors.setCamera(view, proj);
    for (auto& p : parts) {  // screen diameter: size / (distance · 2 tan 20°) · height
      const glm::dvec3 size = p->part->worldMax - p->part->worldMin;
      const double dist = glm::distance(eye, p->part->worldMin + 0.5 * size);
      const Decision d = chooser.choose(p->caps, glm::length(size) * height / (dist * 0.728),
                                        *spectrum, &p->state);
      if (d.path == LightingPath::kWavelet) {
        std::vector<float> rgb(std::size_t(p->transport.rows) * 3);
        p->relighter->relight({core::WaveletPriority::kArea, d.terms}, rgb.data());
        if (core::Status st = p->colors->updateColors(rgb.data(), rgb.size()); !st) return st;
        vertexColors.draw(*p->colors, p->part->worldFromObject);
      } else {  // the map turned by `turn`, seen from the bake's frame (instances: rotated)
        std::vector<glm::vec3> l;
        lighting.inObjectFrame(glm::transpose(turn) * p->object->worldFromBake(), d.shOrder, &l);
        if (core::Status st = prt.setLighting(l); !st) return st;
        prt.draw(*p->sh, p->part->worldFromObject);
      }
    }
    return core::Status::ok();
  }
};

}  // namespace penumbra::sample
