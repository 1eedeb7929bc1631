// Reading and writing reflectance fields (Masselus et al. 2003): a directory of HDR basis images
// and the manifest that says which light basis lit each one (docs/REFLECTANCE_FIELDS.md), checked
// for sizes, measures, coverage and overlap; the row/column acquisition reconstructed into patches.
#include <penumbra/bake/atomic_file.h>
#include <penumbra/bake/exr_writer.h>
#include <penumbra/bake/hdr_image.h>
#include <penumbra/bake/input_file.h>
#include <penumbra/bake/reflectance_field.h>

#include <nlohmann/json.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

namespace penumbra::bake {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

core::Status bad(const std::string& manifest, const std::string& what) {
  return core::Status::invalid(manifest + ": " + what);
}

// Rows and columns of one face → patch images R_r·C_c/S.
core::Status reconstructRowsColumns(const std::string& manifest, ReflectanceField& f) {
  const int n = f.cubeSize;
  std::vector<LightBasis> bases;
  std::vector<core::ImageRgb> images;
  for (int face = 0; face < 6; ++face) {
    std::vector<std::size_t> rows, cols;
    for (std::size_t k = 0; k < f.bases.size(); ++k) {
      const LightBasis& b = f.bases[k];
      if (b.face != face) continue;
      const bool row = b.x0 == 0 && b.x1 == n, col = b.y0 == 0 && b.y1 == n;
      if (row && (!col || rows.size() <= cols.size()))
        rows.push_back(k);
      else if (col)
        cols.push_back(k);
      else
        return bad(manifest, "'" + b.file + "' is neither a row nor a column of face " +
                                 std::to_string(face) + " (row/column acquisition)");
    }
    if (rows.empty() || cols.empty())
      return bad(manifest, "face " + std::to_string(face) + " has " + std::to_string(rows.size()) +
                               " rows and " + std::to_string(cols.size()) +
                               " columns; both are needed");
    const auto tile = [&](std::vector<std::size_t>& list, bool byY) -> core::Status {
      std::sort(list.begin(), list.end(), [&](std::size_t a, std::size_t b) {
        return byY ? f.bases[a].y0 < f.bases[b].y0 : f.bases[a].x0 < f.bases[b].x0;
      });
      int at = 0;
      for (std::size_t k : list) {
        const int lo = byY ? f.bases[k].y0 : f.bases[k].x0,
                  hi = byY ? f.bases[k].y1 : f.bases[k].x1;
        if (lo != at)
          return bad(manifest, std::string("the ") + (byY ? "rows" : "columns") + " of face " +
                                   std::to_string(face) + " do not tile it ('" + f.bases[k].file +
                                   "' starts at " + std::to_string(lo) + ", expected " +
                                   std::to_string(at) + ")");
        at = hi;
      }
      if (at != n)
        return bad(manifest, std::string("the ") + (byY ? "rows" : "columns") + " of face " +
                                 std::to_string(face) + " end at " + std::to_string(at) +
                                 ", not at " + std::to_string(n));
      return core::Status::ok();
    };
    if (core::Status s = tile(rows, true); !s) return s;
    if (core::Status s = tile(cols, false); !s) return s;
    const std::size_t px = std::size_t(f.width) * std::size_t(f.height);
    for (std::size_t r : rows)
      for (std::size_t c : cols) {
        LightBasis b;
        b.face = face;
        b.x0 = f.bases[c].x0;
        b.x1 = f.bases[c].x1;
        b.y0 = f.bases[r].y0;
        b.y1 = f.bases[r].y1;
        b.measure = lightBasisMeasure(b, n);
        b.file = f.bases[r].file + " x " + f.bases[c].file;
        core::ImageRgb img(f.width, f.height);
        for (std::size_t p = 0; p < px; ++p)
          for (int ch = 0; ch < 3; ++ch) {
            double sumR = 0, sumC = 0;
            for (std::size_t k : rows) sumR += f.images[k].rgb[3 * p + ch];
            for (std::size_t k : cols) sumC += f.images[k].rgb[3 * p + ch];
            const double s = 0.5 * (sumR + sumC);
            const double v = f.images[r].rgb[3 * p + ch] * double(f.images[c].rgb[3 * p + ch]);
            img.rgb[3 * p + ch] = s > 0 ? float(v / s) : 0.0f;
          }
        bases.push_back(b);
        images.push_back(std::move(img));
      }
  }
  f.reconstructedPatches = bases.size();
  f.bases = std::move(bases);
  f.images = std::move(images);
  return core::Status::ok();
}

core::Status checkCoverage(const std::string& manifest, const ReflectanceField& f) {
  const int n = f.cubeSize;
  const std::size_t faceTexels = std::size_t(n) * std::size_t(n);
  if (f.bases.front().kind == LightBasisKind::kBox) {
    // Owner of every (cell, texel): a partition covers each exactly once.
    const std::size_t lights = 6 * faceTexels;
    std::vector<std::int32_t> owner(std::size_t(f.cells) * std::size_t(f.cells) * lights, -1);
    for (std::size_t k = 0; k < f.bases.size(); ++k) {
      const LightBasis& b = f.bases[k];
      for (int cy = b.cy0; cy < b.cy1; ++cy)
        for (int cx = b.cx0; cx < b.cx1; ++cx)
          for (int y = b.y0; y < b.y1; ++y)
            for (int x = b.x0; x < b.x1; ++x) {
              const std::size_t cell = std::size_t(cy) * std::size_t(f.cells) + std::size_t(cx);
              std::int32_t& o =
                  owner[cell * lights + std::size_t(b.face) * faceTexels + std::size_t(y) * n + x];
              if (o >= 0)
                return bad(manifest, "'" + f.bases[std::size_t(o)].file + "' and '" + b.file +
                                         "' overlap at texel (" + std::to_string(x) + ", " +
                                         std::to_string(y) + ") of face " + std::to_string(b.face) +
                                         (f.cells > 1 ? " in cell (" + std::to_string(cx) + ", " +
                                                            std::to_string(cy) + ")"
                                                      : std::string()));
              o = std::int32_t(k);
            }
    }
    std::size_t holes = 0;
    double sr = 0;
    for (std::size_t e = 0; e < owner.size(); ++e)
      if (owner[e] < 0) {
        const std::size_t t = e % lights;
        ++holes;
        sr += core::cubeTexelSolidAngle(n, int(t % faceTexels % n), int(t % faceTexels / n));
      }
    if (holes)
      return bad(manifest, std::to_string(holes) + " texels (" + std::to_string(sr) + " sr" +
                               (f.cells > 1 ? " summed over the cells" : "") +
                               ") are lit by no patch: the partition must cover the sphere" +
                               (f.cells > 1 ? " in every cell of the light plane" : ""));
    return core::Status::ok();
  }
  std::size_t holes = 0;
  for (int face = 0; face < 6; ++face)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const glm::dvec3 d = core::cubeTexelDirection(core::CubeFace(face), n, x, y);
        double sum = 0;
        for (const LightBasis& b : f.bases) sum += lightBasisWeight(b, n, d);
        holes += sum < 1e-3;
      }
  if (holes)
    return bad(manifest, std::to_string(holes) +
                             " texels get less than 1e-3 of any Gaussian basis: widen them or "
                             "add bases where no light reached");
  return core::Status::ok();
}

}  // namespace

core::Expected<ReflectanceField> importReflectanceField(const std::string& directory,
                                                        const ReflectanceImportOptions& options) {
  const std::string manifest = (fs::path(directory) / "manifest.json").string();
  std::string text;
  if (core::Status s = readInputFile(manifest, &text); !s) return s;
  const json doc = json::parse(text, nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) return bad(manifest, "is not a JSON object");
  ReflectanceField f;
  try {
    if (doc.value("format", "") != "penumbra-reflectance-field" || doc.value("version", 0) != 1)
      return bad(manifest, "format is not penumbra-reflectance-field version 1");
    f.width = doc.at("width").get<int>();
    f.height = doc.at("height").get<int>();
    f.cubeSize = doc.at("cube_size").get<int>();
    const int n = f.cubeSize;
    if (f.width < 1 || f.height < 1 || f.width > 16384 || f.height > 16384)
      return bad(manifest, "image size " + std::to_string(f.width) + "x" +
                               std::to_string(f.height) + " is outside 1..16384");
    if (n < 1 || n > 64 || (n & (n - 1)) != 0)
      return bad(manifest, "cube_size " + std::to_string(n) + " is not a power of two in 1..64");
    f.cells = doc.value("cells", 1);
    const int cells = f.cells;
    if (cells < 1 || cells > 16 || (cells & (cells - 1)) != 0)
      return bad(manifest, "cells " + std::to_string(cells) + " is not a power of two in 1..16");
    if (doc.contains("plane")) {
      const json& pl = doc.at("plane");
      const auto vec = [&](const char* key, glm::dvec3* out) {
        const auto v = pl.at(key).get<std::vector<double>>();
        if (v.size() != 3 || !std::isfinite(v[0] + v[1] + v[2])) return false;
        *out = glm::dvec3(v[0], v[1], v[2]);
        return true;
      };
      if (!vec("origin", &f.plane.origin) || !vec("u", &f.plane.edgeU) ||
          !vec("v", &f.plane.edgeV) ||
          !(glm::length(glm::cross(f.plane.edgeU, f.plane.edgeV)) > 0.0))
        return bad(manifest, "plane needs finite origin, u and v with u x v != 0");
    }
    const json& images = doc.at("images");
    if (!images.is_array() || images.empty()) return bad(manifest, "lists no images");
    if (images.size() > 6u * std::size_t(n) * std::size_t(n) * 4 * std::size_t(cells * cells))
      return bad(manifest, "lists " + std::to_string(images.size()) + " images, more than " +
                               "four per cube texel and cell");
    for (std::size_t k = 0; k < images.size(); ++k) {
      const json& e = images[k];
      LightBasis b;
      b.file = e.at("file").get<std::string>();
      const std::string who = "image " + std::to_string(k) + " ('" + b.file + "')";
      if (b.file.empty() || b.file.find('/') != std::string::npos || b.file == "..")
        return bad(manifest, who + ": the file must be a plain name in the directory");
      const json& basis = e.at("basis");
      const std::string kind = basis.at("kind").get<std::string>();
      if (kind == "box") {
        b.kind = LightBasisKind::kBox;
        b.face = basis.at("face").get<int>();
        const auto r = basis.at("rect").get<std::vector<int>>();
        if (r.size() != 4) return bad(manifest, who + ": rect takes [x0, y0, x1, y1]");
        b.x0 = r[0];
        b.y0 = r[1];
        b.x1 = r[2];
        b.y1 = r[3];
        if (b.face < 0 || b.face > 5 || b.x0 < 0 || b.y0 < 0 || b.x1 > n || b.y1 > n ||
            b.x0 >= b.x1 || b.y0 >= b.y1)
          return bad(manifest, who + ": box is not a non-empty texel rectangle of a face of the " +
                                   std::to_string(n) + "x" + std::to_string(n) + " cube");
        b.cx1 = b.cy1 = cells;
        if (basis.contains("cells")) {
          const auto c = basis.at("cells").get<std::vector<int>>();
          if (c.size() != 4) return bad(manifest, who + ": cells takes [x0, y0, x1, y1]");
          b.cx0 = c[0];
          b.cy0 = c[1];
          b.cx1 = c[2];
          b.cy1 = c[3];
          if (b.cx0 < 0 || b.cy0 < 0 || b.cx1 > cells || b.cy1 > cells || b.cx0 >= b.cx1 ||
              b.cy0 >= b.cy1)
            return bad(manifest, who + ": cells is not a non-empty rectangle of the " +
                                     std::to_string(cells) + "x" + std::to_string(cells) +
                                     " light-plane grid");
        }
      } else if (kind == "gaussian") {
        if (cells > 1)
          return bad(manifest, who + ": gaussian bases are directional only; a 4D field (cells " +
                                   std::to_string(cells) + ") takes boxes");
        b.kind = LightBasisKind::kGaussian;
        const auto d = basis.at("direction").get<std::vector<double>>();
        b.sigma = basis.at("sigma").get<double>();
        if (d.size() != 3 || !std::isfinite(d[0] + d[1] + d[2]) ||
            std::abs(std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) - 1.0) > 1e-6)
          return bad(manifest, who + ": direction is not a unit vector");
        b.centre = glm::dvec3(d[0], d[1], d[2]);
        if (!(b.sigma > 0 && b.sigma <= 3.14159265358979323846))
          return bad(manifest, who + ": sigma " + std::to_string(b.sigma) + " is outside (0, pi]");
      } else {
        return bad(manifest, who + ": basis kind '" + kind + "' is not box or gaussian");
      }
      if (!f.bases.empty() && f.bases.front().kind != b.kind)
        return bad(manifest, who + ": box and gaussian bases are mixed");
      b.measure = e.at("measure").get<double>();
      b.exposure = e.value("exposure", 1.0);
      if (!(std::isfinite(b.exposure) && b.exposure > 0))
        return bad(manifest, who + ": exposure must be finite and > 0");
      const double m = lightBasisMeasure(b, n);
      if (!(std::abs(b.measure - m) <= options.measureTolerance * m))
        return bad(manifest, who + ": measure " + std::to_string(b.measure) +
                                 " sr, but the basis covers " + std::to_string(m) + " sr");
      auto img = loadHdrImage((fs::path(directory) / b.file).string());
      if (!img) return img.status();
      if (img->width != f.width || img->height != f.height)
        return bad(manifest, who + " is " + std::to_string(img->width) + "x" +
                                 std::to_string(img->height) + ", the field is " +
                                 std::to_string(f.width) + "x" + std::to_string(f.height));
      for (float& v : img->rgb) {
        if (!std::isfinite(v)) return bad(manifest, who + " holds a non-finite value");
        v = float(v / b.exposure);
      }
      f.bases.push_back(b);
      f.images.push_back(std::move(*img));
    }
  } catch (const json::exception& e) {
    return bad(manifest, std::string("malformed: ") + e.what());
  }
  f.measuredImages = f.images.size();
  if (options.rowColumn) {
    if (f.bases.front().kind != LightBasisKind::kBox || f.cells > 1)
      return bad(manifest, "row/column acquisition needs box bases of a 2D field (cells 1)");
    if (core::Status s = reconstructRowsColumns(manifest, f); !s) return s;
  }
  if (core::Status s = checkCoverage(manifest, f); !s) return s;
  return f;
}

core::Status writeReflectanceField(const ReflectanceField& f, const std::string& directory) {
  json images = json::array();
  for (std::size_t k = 0; k < f.bases.size(); ++k) {
    const LightBasis& b = f.bases[k];
    const std::string file = b.file.empty() ? "basis_" + std::to_string(k) + ".exr" : b.file;
    json basis = b.kind == LightBasisKind::kBox
                     ? json{{"kind", "box"}, {"face", b.face}, {"rect", {b.x0, b.y0, b.x1, b.y1}}}
                     : json{{"kind", "gaussian"},
                            {"direction", {b.centre.x, b.centre.y, b.centre.z}},
                            {"sigma", b.sigma}};
    if (f.cells > 1) basis["cells"] = {b.cx0, b.cy0, b.cx1, b.cy1};
    images.push_back(
        {{"file", file}, {"basis", basis}, {"measure", b.measure}, {"exposure", b.exposure}});
    core::ImageRgb img = f.images[k];
    for (float& v : img.rgb) v = float(v * b.exposure);
    if (core::Status s = writeExrRgb((fs::path(directory) / file).string(), img); !s) return s;
  }
  json doc = {{"format", "penumbra-reflectance-field"},
              {"version", 1},
              {"width", f.width},
              {"height", f.height},
              {"cube_size", f.cubeSize},
              {"images", images}};
  if (f.cells > 1) {
    const LightPlane& p = f.plane;
    doc["cells"] = f.cells;
    doc["plane"] = {{"origin", {p.origin.x, p.origin.y, p.origin.z}},
                    {"u", {p.edgeU.x, p.edgeU.y, p.edgeU.z}},
                    {"v", {p.edgeV.x, p.edgeV.y, p.edgeV.z}}};
  }
  const std::string textOut = doc.dump(1) + "\n";
  return writeFileAtomic((fs::path(directory) / "manifest.json").string(), textOut);
}

}  // namespace penumbra::bake
