// Environment-map loading: file → HDR image → layout (equirect, crosses, probe, faces, OpenEXR cube
// strip) → validated core::EnvironmentMap.
#include <penumbra/bake/env_loader.h>

#include "env_layouts.h"
#include "hdr_image_reader.h"

#include <cmath>
#include <filesystem>
#include <system_error>

namespace penumbra::bake {

namespace {

namespace fs = std::filesystem;
using core::EnvironmentMap;
using core::Expected;
using core::ImageRgb;
using core::Status;

constexpr const char* kFaceNames[6] = {"px", "nx", "py", "ny", "pz", "nz"};

std::string sizeText(const ImageRgb& img) {
  return std::to_string(img.width) + "x" + std::to_string(img.height);
}

struct Counts {
  std::size_t nonfinite = 0, negative = 0;
};

// Counts (and, as asked, repairs) bad texels in place.
void scan(ImageRgb& img, const EnvLoadOptions& o, Counts* c) {
  float* p = img.rgb.data();
  for (std::size_t t = 0, n = img.texels(); t < n; ++t, p += 3) {
    bool bad = false, negative = false;
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(p[k])) {
        bad = true;
        if (o.replaceNonFinite) p[k] = 0.0f;
      } else if (p[k] < 0.0f) {
        negative = true;
        if (o.clampNegative) p[k] = 0.0f;
      }
    }
    c->nonfinite += bad;
    c->negative += negative;
  }
}

Status checkFinite(const std::string& source, const EnvLoadOptions& o, const Counts& c) {
  if (c.nonfinite > 0 && !o.replaceNonFinite) {
    return Status::invalid(source + ": " + std::to_string(c.nonfinite) +
                           " non-finite texels (NaN or Inf); pass --replace-nonfinite to replace "
                           "them with 0");
  }
  return Status::ok();
}

Status aspectError(const std::string& path, const ImageRgb& img, const char* need) {
  return Status::invalid(path + ": a " + sizeText(img) +
                         " image does not fit the requested layout (" + need + ")");
}

EnvLayout layoutByAspect(const ImageRgb& img) {
  const long long w = img.width, h = img.height;
  if (w == 2 * h) return EnvLayout::kEquirect;
  if (3 * w == 4 * h) return EnvLayout::kHCross;
  if (4 * w == 3 * h) return EnvLayout::kVCross;
  if (w == h) return EnvLayout::kProbe;
  return EnvLayout::kAuto;
}

Expected<EnvironmentMap> loadFaces(const std::string& path, bool directory, const EnvLoadOptions& o,
                                   EnvLoadStats* stats) {
  EnvironmentMap env;
  env.kind = EnvironmentMap::Kind::kCube;
  env.source = path;
  Counts counts;
  std::string format;
  for (int f = 0; f < 6; ++f) {
    std::string file;
    if (directory) {
      for (const char* ext : {".hdr", ".exr", ".HDR", ".EXR"}) {
        const fs::path candidate = fs::path(path) / (std::string(kFaceNames[f]) + ext);
        std::error_code ec;
        if (fs::exists(candidate, ec)) {
          file = candidate.string();
          break;
        }
      }
      if (file.empty()) {
        return Status::io(path + ": face " + kFaceNames[f] + " not found (looked for " +
                          kFaceNames[f] + ".hdr and " + kFaceNames[f] + ".exr)");
      }
    } else {
      file = path;
      file.replace(file.find("%s"), 2, kFaceNames[f]);
    }
    auto img = detail::readHdrImage(file);
    if (!img) return img.status();
    ImageRgb& face = img->image;
    if (face.width != face.height) {
      return Status::invalid(file + ": cube face is " + sizeText(face) + ", not square");
    }
    if (f > 0 && face.width != env.faces[0].width) {
      return Status::invalid(file + ": cube face is " + sizeText(face) + " but " + kFaceNames[0] +
                             " is " + sizeText(env.faces[0]) + " (faces must be equal-sized)");
    }
    Counts c;
    scan(face, o, &c);
    if (Status s = checkFinite(file, o, c); !s) return s;
    counts.nonfinite += c.nonfinite;
    counts.negative += c.negative;
    if (f == 0) format = img->format;
    env.faces[f] = std::move(face);
  }
  if (stats) {
    stats->texels = env.texels();
    stats->nonfiniteTexels = counts.nonfinite;
    stats->negativeTexels = counts.negative;
    stats->layout = EnvLayout::kFaces;
    stats->format = "6 x " + format;
  }
  return env;
}

}  // namespace

Expected<EnvironmentMap> loadEnvironment(const std::string& path, const EnvLoadOptions& o,
                                         EnvLoadStats* stats) {
  std::error_code ec;
  const bool pattern = path.find("%s") != std::string::npos;
  const bool directory = !pattern && fs::is_directory(path, ec);
  if (pattern || directory) {
    if (o.layout != EnvLayout::kAuto && o.layout != EnvLayout::kFaces) {
      return Status::invalid(path + ": a directory or %s pattern holds six faces; layout " +
                             envLayoutName(o.layout) + " needs a single image");
    }
    return loadFaces(path, directory, o, stats);
  }
  if (o.layout == EnvLayout::kFaces) {
    return Status::invalid(path +
                           ": layout faces needs a directory holding px..nz or a path with %s");
  }

  auto read = detail::readHdrImage(path);
  if (!read) return read.status();
  detail::HdrImage& hdr = *read;
  ImageRgb& img = hdr.image;

  EnvLayout layout = o.layout;
  if (hdr.envmap == detail::ExrEnvmap::kCube) {
    if (layout != EnvLayout::kAuto) {
      return Status::invalid(path +
                             ": an OpenEXR cube map (envmap=cube) has its own layout; use "
                             "layout auto, not " +
                             std::string(envLayoutName(layout)));
    }
    if (img.height != 6 * img.width) {
      return Status::invalid(path + ": envmap=cube needs a " + std::to_string(img.width) + "x" +
                             std::to_string(6 * img.width) + " strip, not " + sizeText(img));
    }
    layout = EnvLayout::kFaces;
  } else if (layout == EnvLayout::kAuto) {
    layout = hdr.envmap == detail::ExrEnvmap::kLatLong ? EnvLayout::kEquirect : layoutByAspect(img);
    if (layout == EnvLayout::kAuto) {
      return Status::invalid(path + ": cannot tell the layout of a " + sizeText(img) +
                             " image (equirect 2:1, hcross 4:3, vcross 3:4, probe 1:1); pass "
                             "--layout");
    }
  }

  const long long w = img.width, h = img.height;
  switch (layout) {
    case EnvLayout::kEquirect:
      if (hdr.envmap != detail::ExrEnvmap::kLatLong && w != 2 * h)
        return aspectError(path, img, "equirect needs 2:1");
      break;
    case EnvLayout::kHCross:
      if (3 * w != 4 * h) return aspectError(path, img, "hcross needs 4:3");
      break;
    case EnvLayout::kVCross:
      if (4 * w != 3 * h) return aspectError(path, img, "vcross needs 3:4");
      break;
    case EnvLayout::kProbe:
      if (w != h) return aspectError(path, img, "probe needs 1:1");
      break;
    default:
      break;
  }

  EnvironmentMap env;
  env.source = path;
  Counts counts;
  if (layout == EnvLayout::kEquirect) {
    scan(img, o, &counts);
    if (Status s = checkFinite(path, o, counts); !s) return s;
    env.kind = EnvironmentMap::Kind::kEquirect;
    env.mapping = hdr.envmap == detail::ExrEnvmap::kLatLong ? core::EquirectMapping::kOpenExrLatLong
                                                            : core::EquirectMapping::kThreeJs;
    env.equirect = std::move(img);
  } else {
    env.kind = EnvironmentMap::Kind::kCube;
    if (layout == EnvLayout::kProbe) {
      // Repair the source before resampling so that a NaN cannot spread.
      scan(img, o, &counts);
      if (Status s = checkFinite(path, o, counts); !s) return s;
      env.faces = detail::resampleProbe(img);
    } else {
      if (layout == EnvLayout::kHCross) env.faces = detail::cutHorizontalCross(img);
      if (layout == EnvLayout::kVCross) env.faces = detail::cutVerticalCross(img);
      if (layout == EnvLayout::kFaces) env.faces = detail::convertExrCubeStrip(img);
      for (ImageRgb& f : env.faces) scan(f, o, &counts);
      if (Status s = checkFinite(path, o, counts); !s) return s;
    }
  }
  if (stats) {
    stats->texels = env.texels();
    stats->nonfiniteTexels = counts.nonfinite;
    stats->negativeTexels = counts.negative;
    stats->layout = layout;
    stats->format = hdr.format;
  }
  return env;
}

}  // namespace penumbra::bake
