// The editor's "Match photo" panel: bake/inverse's solver behind a few widgets
// (match_photo_panel.h).
#include "match_photo_panel.h"

#include <penumbra/bake/import.h>
#include <penumbra/bake/lighting_basis.h>
#include <penumbra/bake/photo_input.h>
#include <penumbra/bake/photo_operator.h>
#include <penumbra/core/environment_lighting.h>
#include <penumbra/gl/tone_map.h>

#include <epoxy/gl.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace penumbra::editor {
namespace {

ImTextureID textureId(unsigned id) { return reinterpret_cast<ImTextureID>(std::uintptr_t(id)); }

}  // namespace

MatchPhotoPanel::~MatchPhotoPanel() {
  if (mapTexture_) glDeleteTextures(1, &mapTexture_);
  if (residualTexture_) glDeleteTextures(1, &residualTexture_);
}

core::Status MatchPhotoPanel::solve(const std::string& model, const std::string& photoPath,
                                    const std::string& maskPath, const std::string& cameraSpec,
                                    int order, bool shadowed, const scene::Camera& view,
                                    const std::string& scenePath) {
  const std::string meshPath = model.empty() ? scenePath : model;
  if (meshPath.empty())
    return core::Status::usage("match photo: no model (open a mesh or name one)");
  auto basis = bake::LightingBasis::sh(order);
  if (!basis) return basis.status();
  auto photo = bake::loadPhoto(photoPath);
  if (!photo) return photo.status();
  std::vector<std::uint8_t> mask;
  if (!maskPath.empty()) {
    auto m = bake::loadMask(maskPath, photo->width, photo->height);
    if (!m) return m.status();
    mask = std::move(*m);
  }
  auto imported = bake::importScene(meshPath, {});
  if (!imported) return imported.status();
  scene::Camera camera = view;
  if (cameraSpec != "view") {
    auto c = scene::parseCamera(cameraSpec, bake::worldBoundsOf(imported->objects));
    if (!c) return c.status();
    camera = *c;
  }
  bake::PhotoOperatorSettings ps;
  ps.mode = shadowed ? bake::PrtMode::kShadowed : bake::PrtMode::kUnshadowed;
  auto op = bake::buildPhotoOperator(imported->objects, camera, photo->width, photo->height, mask,
                                     *basis, ps);
  if (!op) return op.status();
  auto r = bake::solveInverseLighting(*op, *photo, *basis, {});
  if (!r) return r.status();
  // The recovered map and |residual| (scaled to the photo's RMS), for the two previews.
  core::ImageRgb map = basis->toEquirect(r->coefficients, 256);
  core::ImageRgb residual = bake::residualImage(*op, *photo, r->coefficients);
  for (float& v : residual.rgb) v = std::fabs(v);
  upload(map, &mapTexture_, 1.0);
  mapW_ = map.width;
  mapH_ = map.height;
  const double rms = std::max({r->photoRms.x, r->photoRms.y, r->photoRms.z, 1e-30});
  upload(residual, &residualTexture_, 1.0 / rms);
  residualW_ = residual.width;
  residualH_ = residual.height;
  result_ = std::move(*r);
  resultOrder_ = order;
  return core::Status::ok();
}

core::Status MatchPhotoPanel::apply(EditorScene& scene) const {
  if (!result_) return core::Status::usage("match photo: solve first");
  auto lighting = core::environmentLightingFromSh(
      resultOrder_, result_->coefficients,
      core::defaultCubeFaceSize(scene.scene().maxWaveletFaceSize()));
  if (!lighting) return lighting.status();
  lighting->name = "matched";
  lighting->source = "match photo";
  scene::Scene& s = scene.scene();
  if (core::Status st = s.addEnvironment(std::move(*lighting)); !st) return st;  // replaces
  return s.setEnvironment("matched");
}

void MatchPhotoPanel::upload(const core::ImageRgb& image, unsigned* texture, double scale) {
  gl::RgbaImage rgba;
  rgba.width = image.width;
  rgba.height = image.height;
  rgba.rgba.assign(image.texels() * 4, 1.0f);
  for (std::size_t i = 0; i < image.texels(); ++i)
    for (std::size_t c = 0; c < 3; ++c) rgba.rgba[i * 4 + c] = float(image.rgb[i * 3 + c] * scale);
  const std::vector<std::uint8_t> srgb = gl::toneMapToSrgb8(rgba, {});
  if (!*texture) glGenTextures(1, texture);
  glBindTexture(GL_TEXTURE_2D, *texture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, image.width, image.height, 0, GL_RGB, GL_UNSIGNED_BYTE,
               srgb.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glBindTexture(GL_TEXTURE_2D, 0);
}

void MatchPhotoPanel::draw(EditorScene* scene, const scene::Camera& view) {
  ImGui::InputText("photo", photo_, sizeof photo_);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("linear EXR/HDR of the open model");
  ImGui::InputText("mask", mask_, sizeof mask_);
  ImGui::InputText("camera", camera_, sizeof camera_);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("view (the editor's camera) or eye=x,y,z;target=x,y,z;fov=deg[;up=x,y,z]");
  ImGui::InputText("model", model_, sizeof model_);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("a mesh file; empty: the open scene's file");
  ImGui::SliderInt("SH order", &order_, 2, 8);
  ImGui::Checkbox("shadowed transfer", &shadowed_);
  if (ImGui::Button("Solve")) {
    const core::Status s = solve(model_, photo_, mask_, camera_, order_, shadowed_, view,
                                 scene ? scene->path() : std::string());
    status_ = s ? "" : s.message();
  }
  if (result_ && scene) {
    ImGui::SameLine();
    if (ImGui::Button("Apply to scene")) {
      const core::Status s = apply(*scene);
      status_ = s ? "lit by the matched lighting" : s.message();
    }
  }
  if (!status_.empty()) ImGui::TextWrapped("%s", status_.c_str());
  if (!result_) return;
  const bake::RegularizedSolution& red = result_->channels[0];
  ImGui::Text("%zu pixels, lambda %.3g (GCV), relative residual %.2e", result_->equations,
              red.lambda, result_->residualRms.x / std::max(result_->photoRms.x, 1e-30));
  const float w = std::max(64.0f, ImGui::GetContentRegionAvail().x);
  ImGui::TextDisabled("recovered map (equirect)");
  if (mapTexture_) ImGui::Image(textureId(mapTexture_), ImVec2(w, w * float(mapH_) / float(mapW_)));
  ImGui::TextDisabled("|photo - fit| / photo RMS");
  if (residualTexture_)
    ImGui::Image(textureId(residualTexture_),
                 ImVec2(w, w * float(residualH_) / float(std::max(residualW_, 1))));
}

}  // namespace penumbra::editor
