// penumbra-editor's behaviour: opening scenes and maps, the script commands of docs/EDITOR.md,
// orbit/pan/zoom camera gestures, screenshots of the offscreen view and lat-long previews.
#include "editor_app.h"

#include <penumbra/bake/atomic_file.h>
#include <penumbra/bake/image_writer.h>
#include <penumbra/core/environment.h>
#include <penumbra/core/rotation.h>
#include <penumbra/core/sh.h>

#include <glm/ext/scalar_constants.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

namespace penumbra::editor {
namespace {

bool isEnvironmentFile(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ".exr" || e == ".hdr";
}

core::Status atLine(const ScriptCommand& c, const core::Status& s) {
  if (s) return s;
  return core::Status(s.errorClass(), "script line " + std::to_string(c.line) + " (" + c.name +
                                          "): " + s.message());
}

void copyPath(char* dst, std::size_t size, const std::string& src) {
  std::strncpy(dst, src.c_str(), size - 1);
  dst[size - 1] = '\0';
}

}  // namespace

core::Expected<std::unique_ptr<EditorApp>> EditorApp::create() {
  auto display = ViewDisplay::create();
  if (!display) return display.status();
  return std::unique_ptr<EditorApp>(new EditorApp(std::move(display.value())));
}

void EditorApp::note(const core::Status& s) { status_ = s ? "" : s.message(); }

core::Status EditorApp::openScene(const std::string& path) {
  auto scene = EditorScene::open(path);
  if (!scene) return scene.status();
  const std::string env = scene_ ? scene_->environmentPath() : std::string();
  // The reference and its view belong to the old scene's drawables.
  errors_ = ObjectErrors();
  referenceView_.reset();
  viewMode_ = ViewMode::kDrawn;
  scene_ = std::move(scene.value());
  scene_->scene().setDrawTiming(true);
  copyPath(scenePath_, sizeof scenePath_, path);
  sceneWarnings_ = scene_->isBakedScene() ? bakedSceneWarnings(scene_->scene().baked().directory())
                                          : std::vector<Warning>();
  settings_.autoCamera = true;
  reframe();
  previewDirty_ = true;
  if (!env.empty()) return openEnvironment(env);  // keep the map across scenes
  // A baked scene lights itself with its first baked environment unless a map is loaded.
  if (!scene_->defaultEnvironment().empty())
    return scene_->setBakedEnvironment(scene_->defaultEnvironment());
  return core::Status::ok();
}

core::Status EditorApp::openEnvironment(const std::string& path) {
  if (!scene_) return core::Status::usage("env " + path + ": open a scene first");
  if (auto s = scene_->setEnvironment(path); !s) return s;
  copyPath(envPath_, sizeof envPath_, path);
  previewDirty_ = true;
  // Other maps beside this one, for the chooser.
  envChoices_.clear();
  std::error_code ec;
  const auto dir = std::filesystem::path(path).parent_path();
  for (const auto& e : std::filesystem::directory_iterator(dir.empty() ? "." : dir, ec)) {
    if (e.is_regular_file(ec) && isEnvironmentFile(e.path().string()))
      envChoices_.push_back(e.path().string());
  }
  std::sort(envChoices_.begin(), envChoices_.end());
  return core::Status::ok();
}

core::Status EditorApp::openAccuracy(const std::string& dir) {
  auto curves = loadAccuracyCurves(dir);
  if (!curves) return curves.status();
  accuracy_ = std::move(curves.value());
  accuracyDir_ = dir;
  return core::Status::ok();
}

core::Status EditorApp::openDropped(const std::string& path) {
  return isEnvironmentFile(path) ? openEnvironment(path) : openScene(path);
}

void EditorApp::setWindowSize(int fbW, int fbH) {
  if (fbW < 1 || fbH < 1) return;
  const int before = viewWidth() * 100000 + viewHeight();
  windowW_ = fbW;
  windowH_ = fbH;
  if (viewWidth() * 100000 + viewHeight() != before && !fixedW_) reframe();
}

int EditorApp::viewWidth() const { return fixedW_ ? fixedW_ : viewRegion().width; }
int EditorApp::viewHeight() const { return fixedH_ ? fixedH_ : viewRegion().height; }

bool EditorApp::fixedSize(int* w, int* h) const {
  *w = fixedW_ + panelWidth_;
  *h = fixedH_;
  return fixedW_ > 0;
}

bool EditorApp::overView(double x, double y) const {
  const Region r = viewRegion();
  return x >= r.x && x < r.x + r.width && y >= r.y && y < r.y + r.height;
}

void EditorApp::setSceneFile(const std::string& path) {
  copyPath(sceneFile_, sizeof sceneFile_, path);
}

void EditorApp::reframe() {
  if (!scene_ || !settings_.autoCamera) return;
  // penumbra-render's --camera auto with its default --fov 40.
  settings_.camera =
      scene::autoCamera(scene_->bounds(), double(viewWidth()) / double(viewHeight()), 40);
}

core::Status EditorApp::renderView() {
  const int w = viewWidth(), h = viewHeight();
  if (!view_ || view_->width() != w || view_->height() != h) {
    view_.reset();
    auto fb = gl::Framebuffer::create(w, h);
    if (!fb) return fb.status();
    view_.emplace(std::move(fb.value()));
  }
  if (scene_) {
    scene_->render(settings_, *view_);
    if (scene_->hasEnvironment()) errors_.update(scene_->scene());
    if (viewMode_ != ViewMode::kDrawn && errors_.referenceOn()) {
      if (!referenceView_) {
        auto rv = ReferenceView::create(scene_->scene());
        if (!rv) return rv.status();
        referenceView_ = std::move(*rv);
      }
      // Nothing to show before the first pass: the drawn frame stays.
      if (errors_.reference().version > 0)
        if (core::Status st =
                referenceView_->draw(viewMode_, errors_, settings_.camera, *view_, heatScale_);
            !st)
          return st;
    }
  } else {
    view_->clear(glm::vec4(glm::vec3(0.18f), 1.0f));
  }
  return core::Status::ok();
}

void EditorApp::presentView(int fbW, int fbH) {
  if (!view_) return;
  // Letterbox the view into its region, keeping its aspect (GL's origin is bottom-left).
  const Region r = editor::viewRegion(fbW, fbH, panelWidth_);
  const double s = std::min(double(r.width) / view_->width(), double(r.height) / view_->height());
  const int w = std::max(1, int(view_->width() * s)), h = std::max(1, int(view_->height() * s));
  display_.draw(*view_, displayTone(), r.x + (r.width - w) / 2,
                fbH - (r.y + r.height) + (r.height - h) / 2, w, h);
}

gl::ToneMapSettings EditorApp::displayTone() const {
  // The heat map's colours are display values already.
  if (viewMode_ != ViewMode::kDifference) return settings_.tone;
  gl::ToneMapSettings t;
  t.exposureEv = 0;
  t.curve = gl::ToneCurve::kClamp;
  return t;
}

bool EditorApp::windowScreenshotDue(std::string* path) {
  if (windowShot_.empty() || --windowShotFrames_ > 0) return false;
  *path = std::move(windowShot_);
  windowShot_.clear();
  return true;
}

core::Status EditorApp::screenshot(const std::string& path) {
  if (auto s = renderView(); !s) return s;
  const gl::RgbaImage image = view_->readColor();
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ".exr" ? bake::writeLinearExrRgba(path, image.width, image.height, image.rgba)
                     : bake::writePngRgb8(path, image.width, image.height,
                                          gl::toneMapToSrgb8(image, displayTone()));
}

void EditorApp::orbit(double dx, double dy) {
  scene::Camera& c = settings_.camera;
  settings_.autoCamera = false;
  const double k = glm::pi<double>() / double(std::max(viewHeight(), 1));  // half a turn per height
  glm::dvec3 offset = c.eye - c.target;
  offset = glm::dmat3(glm::rotate(glm::dmat4(1.0), -dx * k, c.up)) * offset;
  const glm::dvec3 right = glm::normalize(glm::cross(-offset, c.up));
  const glm::dvec3 pitched = glm::dmat3(glm::rotate(glm::dmat4(1.0), -dy * k, right)) * offset;
  // Stop short of the poles: looking along up makes the view matrix degenerate.
  if (std::abs(glm::dot(glm::normalize(pitched), glm::normalize(c.up))) < 0.995) offset = pitched;
  c.eye = c.target + offset;
  scene::fitClipPlanes(&c, scene_ ? scene_->bounds() : scene::Bounds());
}

void EditorApp::pan(double dx, double dy) {
  scene::Camera& c = settings_.camera;
  settings_.autoCamera = false;
  const glm::dvec3 f = c.target - c.eye;
  const double perPixel = 2 * glm::length(f) * std::tan(glm::radians(c.fovYDeg) / 2) /
                          double(std::max(viewHeight(), 1));
  const glm::dvec3 right = glm::normalize(glm::cross(f, c.up));
  const glm::dvec3 up = glm::normalize(glm::cross(right, f));
  const glm::dvec3 move = (-dx * right + dy * up) * perPixel;
  c.eye += move;
  c.target += move;
  scene::fitClipPlanes(&c, scene_ ? scene_->bounds() : scene::Bounds());
}

void EditorApp::zoom(double factor) {
  scene::Camera& c = settings_.camera;
  settings_.autoCamera = false;
  c.eye = c.target + (c.eye - c.target) * std::clamp(factor, 1e-3, 1e3);
  scene::fitClipPlanes(&c, scene_ ? scene_->bounds() : scene::Bounds());
}

void EditorApp::rotateEnvironmentBy(double deg) {
  settings_.rotateYDeg = std::remainder(settings_.rotateYDeg + deg, 360.0);
}

core::Status EditorApp::execute(const ScriptCommand& c, int* waitFrames, bool* quit) {
  *waitFrames = 0;
  const auto& a = c.args;
  double d = 0;
  if (c.name == "open") return atLine(c, openScene(a[0]));
  if (c.name == "env") return atLine(c, openEnvironment(a[0]));
  if (c.name == "environment") {
    if (!scene_) return atLine(c, core::Status::usage("open a scene first"));
    previewDirty_ = true;
    return atLine(c, scene_->setBakedEnvironment(a[0]));
  }
  if (c.name == "path") {
    if (!scene_) return atLine(c, core::Status::usage("open a scene first"));
    return atLine(c, scene_->setPolicy(a[0]));
  }
  if (c.name == "albedo") {
    return atLine(c, setAlbedo(a[0], glm::vec3(std::stof(a[1]), std::stof(a[2]), std::stof(a[3]))));
  }
  if (c.name == "rotate-y") {
    parseDouble(a[0], &settings_.rotateYDeg);
  } else if (c.name == "exposure") {
    parseDouble(a[0], &settings_.tone.exposureEv);
  } else if (c.name == "camera") {
    if (a[0] == "auto") {
      settings_.autoCamera = true;
      reframe();
    } else {
      auto cam = scene::parseCamera(a[0], scene_ ? scene_->bounds() : scene::Bounds());
      if (!cam) return atLine(c, core::Status::usage(cam.status().message()));
      settings_.camera = *cam;
      settings_.autoCamera = false;
    }
  } else if (c.name == "orbit") {
    double e = 0;
    parseDouble(a[0], &d);
    parseDouble(a[1], &e);
    const double perPixel = 180.0 / double(std::max(viewHeight(), 1));
    orbit(d / perPixel, e / perPixel);
  } else if (c.name == "zoom") {
    parseDouble(a[0], &d);
    zoom(d);
  } else if (c.name == "size") {
    parseInt(a[0], &fixedW_);
    parseInt(a[1], &fixedH_);
    reframe();
  } else if (c.name == "frames") {
    parseInt(a[0], waitFrames);
  } else if (c.name == "effect") {
    const bool on = a[1] == "on";
    if (a[0] == "shadows") {
      settings_.effects.shadows = on;
    } else if (a[0] == "all-frequency") {
      settings_.effects.allFrequency = on;
    } else if (!on) {
      // Interreflection on is what a pack draws: it holds one transfer.
      return atLine(c, core::Status::usage("interreflection off: not available yet (a pack "
                                           "holds one SH transfer; its META says which)"));
    }
  } else if (c.name == "override") {
    if (!scene_) return atLine(c, core::Status::usage("open a scene first"));
    int value = 0;
    if (a[1] == "wavelet" || a[1] == "triple") {
      parseInt(a[2], &value);
      return atLine(c, a[1] == "wavelet" ? scene_->overrideWavelet(a[0], value)
                                         : scene_->overrideTriple(a[0], value));
    }
    if (a[1] == "auto") return atLine(c, scene_->overrideAuto(a[0]));
    if (a[1] == "none") return atLine(c, scene_->overrideOrder(a[0], 0));
    int order = 0;
    if (a[1] == "sh") parseInt(a[2], &order);
    return atLine(c, scene_->overrideOrder(a[0], order));
  } else if (c.name == "budget") {
    parseDouble(a[0], &d);
    if (!scene_) return atLine(c, core::Status::usage("open a scene first"));
    return atLine(c, scene_->setErrorBudget(d));
  } else if (c.name == "background") {
    settings_.envBackground = a[0] == "env";
  } else if (c.name == "tone") {
    settings_.tone.curve = a[0] == "aces"       ? gl::ToneCurve::kAces
                           : a[0] == "reinhard" ? gl::ToneCurve::kReinhard
                                                : gl::ToneCurve::kClamp;
  } else if (c.name == "accuracy") {
    return atLine(c, openAccuracy(a[0]));
  } else if (c.name == "screenshot-window") {
    // Taken at the end of the second frame from now: ImGui lays out new windows in one.
    windowShot_ = a[0];
    windowShotFrames_ = 2;
    *waitFrames = 2;
  } else if (c.name == "reference") {
    if (!scene_) return atLine(c, core::Status::usage("open a scene first"));
    int cube = 0;
    if (a.size() > 1) parseInt(a[1], &cube);
    errors_.setReference(a[0] == "on", scene_->scene(), cube);
    if (a[0] == "off") viewMode_ = ViewMode::kDrawn;
  } else if (c.name == "reference-wait") {
    if (!scene_) return atLine(c, core::Status::usage("open a scene first"));
    if (core::Status st = renderView(); !st) return atLine(c, st);  // the lighting it follows
    return atLine(c, errors_.waitForReference(scene_->scene()));
  } else if (c.name == "view") {
    viewMode_ = a[0] == "reference"    ? ViewMode::kReference
                : a[0] == "difference" ? ViewMode::kDifference
                : a[0] == "split"      ? ViewMode::kSplit
                                       : ViewMode::kDrawn;
    if (viewMode_ != ViewMode::kDrawn && !errors_.referenceOn())
      return atLine(c, core::Status::usage("view " + a[0] + ": turn the reference on first"));
  } else if (c.name == "heat-scale") {
    parseDouble(a[0], &d);
    heatScale_ = float(d);
  } else if (c.name == "panel") {
    parseInt(a[0], &panelWidth_);
    reframe();
  } else if (c.name == "select") {
    if (!scene_) return atLine(c, core::Status::usage("open a scene first"));
    const auto i = scene_->scene().findDrawable(a[0]);
    if (!i) return atLine(c, core::Status::invalid("select: no object '" + a[0] + "'"));
    selected_ = int(*i);
  } else if (c.name == "save-lighting") {
    return atLine(c, saveLighting(a[0]));
  } else if (c.name == "load-lighting") {
    return atLine(c, loadLighting(a[0]));
  } else if (c.name == "report") {
    if (core::Status st = renderView(); !st) return atLine(c, st);
    return atLine(c, writeReport(a[0]));
  } else if (c.name == "screenshot") {
    return atLine(c, screenshot(a[0]));
  } else if (c.name == "quit") {
    *quit = true;
  }
  return core::Status::ok();
}

void EditorApp::recordFrameTime(double ms) {
  frameMs_.push_back(float(ms));
  if (frameMs_.size() > 240) frameMs_.pop_front();
  frameSum_ += ms;
  ++frameCount_;
}

double EditorApp::meanFrameMs() const { return frameCount_ ? frameSum_ / double(frameCount_) : 0; }

void EditorApp::refreshPreviews() {
  const core::EnvironmentMap* env = scene_ ? scene_->environment() : nullptr;
  if (!env) return;
  if (!previewDirty_ && previewRotation_ == settings_.rotateYDeg &&
      previewExposure_ == settings_.tone.exposureEv)
    return;
  // World-frame lat-long (three.js mapping) of what lights the scene: L(Rᵀd) and its windowed SH.
  constexpr int kW = 192, kH = 96;
  const glm::dmat3 rt = glm::transpose(core::rotationAboutY(settings_.rotateYDeg));
  const int order = scene_->lightingOrder();
  const std::vector<glm::dvec3>& sh = scene_->lightingRadiance();
  gl::RgbaImage a, b;
  a.width = b.width = kW;
  a.height = b.height = kH;
  a.rgba.resize(std::size_t(kW) * kH * 4);
  b.rgba.resize(a.rgba.size());
  std::vector<double> y(std::size_t(core::shCount(order)));
  for (int j = 0; j < kH; ++j) {
    for (int i = 0; i < kW; ++i) {
      const glm::dvec3 d =
          rt * core::equirectTexelDirection(core::EquirectMapping::kThreeJs, kW, kH, i, j);
      const glm::dvec3 l = core::sampleEnvironment(*env, d);
      core::shEvaluate(order, d, y.data());
      glm::dvec3 r(0);
      for (std::size_t k = 0; k < y.size(); ++k) r += sh[k] * y[k];
      float* pa = &a.rgba[(std::size_t(j) * kW + std::size_t(i)) * 4];
      float* pb = &b.rgba[(std::size_t(j) * kW + std::size_t(i)) * 4];
      for (int c = 0; c < 3; ++c) {
        pa[c] = float(l[c]);
        pb[c] = float(r[c]);
      }
    }
  }
  original_.upload(kW, kH, gl::toneMapToSrgb8(a, settings_.tone).data());
  reconstruction_.upload(kW, kH, gl::toneMapToSrgb8(b, settings_.tone).data());
  previewRotation_ = settings_.rotateYDeg;
  previewExposure_ = settings_.tone.exposureEv;
  previewDirty_ = false;
}

}  // namespace penumbra::editor
