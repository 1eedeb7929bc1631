// penumbra-bench: measurements of the library as a whole. `accuracy`: error against time for
// every quality knob (accuracy.h), written as CSV per knob, PNG plots and a Markdown summary.
#include "accuracy.h"

#include <penumbra/bake/env_loader.h>
#include <penumbra/bake/import.h>
#include <penumbra/bake/mesh_prep.h>
#include <penumbra/bake/scene_file.h>
#include <penumbra/bake/scene_plan.h>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include <CLI/CLI.hpp>

#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <new>

namespace fs = std::filesystem;
using namespace penumbra;

namespace {

double top01Share(const core::EnvironmentMap& m) {
  std::vector<double> e;
  auto add = [&](const glm::vec3& c, double w) {
    e.push_back((0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z) * w);
  };
  if (m.kind == core::EnvironmentMap::Kind::kEquirect) {
    for (int j = 0; j < m.equirect.height; ++j)
      for (int i = 0; i < m.equirect.width; ++i)
        add(m.equirect.at(i, j),
            core::equirectTexelSolidAngle(m.mapping, m.equirect.width, m.equirect.height, i, j));
  } else {
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < m.cubeSize(); ++j)
        for (int i = 0; i < m.cubeSize(); ++i)
          add(m.faces[f].at(i, j), core::cubeTexelSolidAngle(m.cubeSize(), i, j));
  }
  std::sort(e.begin(), e.end(), std::greater<>());
  double total = 0, top = 0;
  const std::size_t k = std::max<std::size_t>(1, e.size() / 1000);
  for (std::size_t i = 0; i < e.size(); ++i) total += e[i], top += i < k ? e[i] : 0;
  return total > 0 ? top / total : 0;
}

std::string stemOf(const std::string& p) { return fs::path(p).stem().string(); }

fs::path plotScript() {
  char buf[4096];
  const ssize_t len = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (len > 0) {
    buf[len] = 0;
    const fs::path next = fs::path(buf).parent_path() / "plot_accuracy.py";
    if (fs::exists(next)) return next;
    const fs::path share =
        fs::path(buf).parent_path().parent_path() / "share/penumbra/plot_accuracy.py";
    if (fs::exists(share)) return share;
  }
  return fs::path(PENUMBRA_BENCH_SOURCE_DIR) / "plot_accuracy.py";
}

bool byFrame(const std::string& file) {
  return file != "prt_rays" && file != "prt_bounces" && file != "wavelet_cube" &&
         file != "wavelet_rays_per_texel";
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

void writeSummary(const fs::path& out, const std::vector<bench::KnobTable>& tables, bool quick,
                  double seconds) {
  std::ofstream md(out / "summary.md");
  md << "# penumbra-bench accuracy " << (quick ? "(--quick)" : "(full)") << "\n\n"
     << "Run time " << fmt("%.1f", seconds) << " s. Errors are relative L2 (vertex space; image "
     << "space = CPU-rasterized Gouraud image of the same vertex colours). Times are medians.\n"
     << "Knee: first setting after which doubling the knob's time (frame ms, or bake s for "
     << "prt_rays, prt_bounces, wavelet_cube, wavelet_rays_per_texel) buys less than 16% less "
        "error (log-log slope > "
        "-0.25).\n\n";
  for (const auto& t : tables) {
    md << "## " << t.file
       << "\n\n| knob | value | map | mesh | err vertex | err image | bake s | frame ms | neg frac "
          "|\n"
       << "|---|---|---|---|---|---|---|---|---|\n";
    std::map<std::string, std::vector<bench::AccuracyRow>> curves;
    std::vector<std::string> orderSeen;
    for (const auto& r : t.rows) {
      md << "| " << r.knob << " | " << r.value << " | " << r.map << " | " << r.mesh << " | "
         << fmt("%.3g", r.errorVertex) << " | " << fmt("%.3g", r.errorImage) << " | "
         << fmt("%.3g", r.bakeSeconds) << " | " << fmt("%.3g", r.frameMs) << " | "
         << fmt("%.2f", r.negativeFraction) << " |\n";
      const std::string key = r.knob + " / " + r.map + " / " + r.mesh;
      if (!curves.count(key)) orderSeen.push_back(key);
      curves[key].push_back(r);
    }
    md << "\nReference: " << (t.rows.empty() ? "" : t.rows[0].reference) << "\n\n";
    for (const auto& key : orderSeen) {
      const auto& c = curves[key];
      const std::size_t k = bench::kneeIndex(c, byFrame(t.file));
      std::string cheap = "none";
      for (const auto& r : c)
        if (r.errorVertex <= 0.05) {
          cheap = r.value;
          break;
        }
      const bool none = k + 1 == c.size();
      md << "- " << key << ": " << (none ? "no knee in range; last" : "knee at") << " **"
         << c[k].value << "** (error " << fmt("%.3g", c[k].errorVertex)
         << "); cheapest within 5%: " << cheap << "\n";
    }
    md << "\n";
  }
}

// --scene: the scene's objects in world space (scene transform · node transforms, the scene's
// albedo or the file's), decimated, each with the other objects of its planner component as
// occluders (what the scene bake traces together); the scene's maps with its load options.
struct SceneAssets {
  std::string name;
  std::vector<bench::BenchMap> maps;
  std::vector<bench::BenchMeshEntry> meshes;
  std::vector<std::size_t> heroes;
};

core::Expected<SceneAssets> loadSceneAssets(const std::string& path, std::size_t target) {
  auto scene = bake::loadScene(path);
  if (!scene) return scene.status();
  SceneAssets out;
  out.name = scene->name;
  if (scene->objects.empty())
    return core::Status::invalid(path + ": /objects: the scene has no object to bench");
  if (scene->environments.empty())
    return core::Status::invalid(path + ": /environments: the scene has no environment map");
  std::vector<bake::LoadedObject> loaded(scene->objects.size());
  for (std::size_t i = 0; i < scene->objects.size(); ++i) {
    const bake::SceneObject& o = scene->objects[i];
    const std::string ptr = path + ": /objects/" + std::to_string(i);
    bake::ImportOptions io;
    io.prep.subdivideToVertices = o.subdivideTo;
    io.albedoOverride = o.albedo;
    auto imp = bake::importScene(o.mesh, io);
    if (!imp)
      return core::Status(imp.status().errorClass(), ptr + "/mesh: " + imp.status().message());
    for (const auto& m : imp->objects)
      if (!o.node || m.name == *o.node || m.name.rfind(*o.node + "#", 0) == 0) {
        loaded[i].parts.push_back(m);
        loaded[i].parts.back().worldFromObject = o.transform * m.worldFromObject;
      }
    if (loaded[i].parts.empty())
      return core::Status::invalid(ptr + "/node: no object named '" + o.node.value_or("") +
                                   "' in " + o.mesh);
    loaded[i].world = bake::worldGeometryOf(loaded[i].parts);
  }
  const bake::ScenePlan plan = bake::planScene(*scene, loaded);
  std::vector<bake::MeshObject> world(scene->objects.size());
  for (std::size_t i = 0; i < scene->objects.size(); ++i) {
    bake::MeshObject& w = world[i];
    w.name = scene->objects[i].name;
    // One albedo per bench object: the scene's, else the first part's material.
    w.albedo = loaded[i].parts.front().albedo;
    for (const auto& part : loaded[i].parts) {
      const glm::dmat3 nrm = glm::transpose(glm::inverse(glm::dmat3(part.worldFromObject)));
      const auto base = std::uint32_t(w.positions.size());
      for (std::size_t v = 0; v < part.positions.size(); ++v) {
        w.positions.push_back(
            glm::vec3(part.worldFromObject * glm::dvec4(glm::dvec3(part.positions[v]), 1.0)));
        const glm::dvec3 n = nrm * glm::dvec3(part.normals[v]);
        const double len = glm::length(n);
        w.normals.push_back(len > 0 ? glm::vec3(n / len) : glm::vec3(0.0f));
      }
      for (auto idx : part.indices) w.indices.push_back(base + idx);
    }
    w = bench::decimateMesh(w, target);
    w.name = scene->objects[i].name;
  }
  for (std::size_t i = 0; i < scene->objects.size(); ++i) {
    bench::BenchMeshEntry e{scene->objects[i].name, world[i], {}};
    for (std::size_t j = 0; j < scene->objects.size(); ++j)
      if (j != i && plan.objects[j].component == plan.objects[i].component)
        e.occluders.push_back(world[j]);
    if (scene->objects[i].effects.allFrequency)
      e.waveletCube = scene->objects[i].effects.allFrequency->cube;
    if (scene->objects[i].hero) out.heroes.push_back(out.meshes.size());
    out.meshes.push_back(std::move(e));
  }
  for (std::size_t i = 0; i < scene->environments.size(); ++i) {
    const bake::SceneEnvironment& env = scene->environments[i];
    bake::EnvLoadOptions lo;
    if (!bake::parseEnvLayout(env.layout, &lo.layout)) lo.layout = bake::EnvLayout::kAuto;
    lo.clampNegative = env.clampNegative;
    auto m = bake::loadEnvironment(env.path, lo);
    if (!m)
      return core::Status(m.status().errorClass(), path + ": /environments/" + std::to_string(i) +
                                                       ": " + m.status().message());
    out.maps.push_back({env.name, std::move(*m), 0});
    out.maps.back().top01Share = top01Share(out.maps.back().map);
  }
  return out;
}

// The Ng 2003 comparison wants a strong small sun: the overpass map when given, else the map with
// the largest share of energy in its brightest 0.1% of texels (a single texel map is a delta
// light, not a sun).
int sunMapOf(const std::vector<bench::BenchMap>& maps) {
  int sun = 0;
  for (std::size_t i = 0; i < maps.size(); ++i) {
    if (maps[i].name == "pedestrian_overpass_1k") return int(i);
    if (maps[i].top01Share < 0.99 && maps[i].top01Share > maps[std::size_t(sun)].top01Share)
      sun = int(i);
  }
  return sun;
}

int runAccuracyCommand(const std::string& scene, bool quick, const std::string& outDir,
                       const std::string& dataDir, int runs, int threads, bool plots,
                       std::size_t vertices) {
  const auto start = std::chrono::steady_clock::now();
  bench::AccuracyConfig config;
  config.quick = quick;
  config.runs = std::max(3, runs);
  config.threads = threads;
  config.imageSize = quick ? 96 : 160;
  config.log = [&](const std::string& s) {
    const double t =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "[%6.1f s] %s\n", t, s.c_str());
  };
  const std::size_t target = vertices ? vertices : (quick ? 800 : 1500);
  if (!scene.empty()) {
    // Every object of the scene (quick: smaller), every map (quick: the first and the sun map).
    auto assets = loadSceneAssets(scene, vertices ? vertices : (quick ? 400 : 1500));
    if (!assets) {
      std::cerr << "penumbra-bench accuracy: " << assets.status().message() << "\n";
      return assets.status().exitCode();
    }
    const int sun = sunMapOf(assets->maps);
    config.scene = assets->name;
    config.shOnEveryMesh = true;
    config.meshes = std::move(assets->meshes);
    config.heroes = std::move(assets->heroes);
    if (quick) {
      config.maps = {assets->maps[0]};
      if (sun != 0) config.maps.push_back(assets->maps[std::size_t(sun)]);
      config.sunMap = sun != 0 ? 1 : 0;
    } else {
      config.maps = std::move(assets->maps);
      config.sunMap = sun;
    }
    if (config.heroes.empty()) config.log("the scene has no hero object: no wavelet knob runs");
  } else {
    const std::string worlds = "/usr/share/blender/datafiles/studiolights/world/";
    std::vector<std::string> mapPaths;
    for (const char* n :
         {"courtyard", "city", "forest", "interior", "night", "studio", "sunrise", "sunset"})
      mapPaths.push_back(worlds + n + ".exr");
    std::vector<std::string> meshPaths = {
        "/usr/share/assimp/models/PLY/Wuson.ply",
        "/usr/share/assimp/models/glTF2/draco/2CylinderEngine.gltf"};
    if (!dataDir.empty()) {
      mapPaths.push_back(dataDir + "/envmaps/pedestrian_overpass_1k.hdr");
      mapPaths.push_back(dataDir + "/envmaps/spot1Lux.hdr");
      meshPaths.push_back(dataDir + "/meshes/bun_zipper.ply");
      meshPaths.push_back(dataDir + "/meshes/teapot.obj");
    }
    bake::EnvLoadOptions envOptions;
    envOptions.clampNegative = true;  // Blender's DWAB maps carry small negative artefacts
    envOptions.replaceNonFinite = true;
    std::vector<bench::BenchMap> allMaps;
    for (const auto& p : mapPaths) {
      auto m = bake::loadEnvironment(p, envOptions);
      if (!m) {
        std::cerr << "penumbra-bench accuracy: " << m.status().message() << "\n";
        return m.status().exitCode();
      }
      allMaps.push_back({stemOf(p), std::move(*m), 0});
      allMaps.back().top01Share = top01Share(allMaps.back().map);
    }
    const int sun = sunMapOf(allMaps);
    if (quick) {
      // The first map, the sun map and (with --data) the single-texel map.
      std::vector<bench::BenchMap> few = {allMaps[0]};
      if (sun != 0) few.push_back(allMaps[std::size_t(sun)]);
      for (const auto& m : allMaps)
        if (m.name == "spot1Lux") few.push_back(m);
      config.sunMap = sun != 0 ? 1 : 0;
      config.maps = std::move(few);
    } else {
      config.sunMap = sun;
      config.maps = std::move(allMaps);
    }
    for (std::size_t i = 0; i < meshPaths.size() && (!quick || i == 0); ++i) {
      auto m = bench::loadBenchMesh(meshPaths[i]);
      if (!m) {
        std::cerr << "penumbra-bench accuracy: " << m.status().message() << "\n";
        return m.status().exitCode();
      }
      bench::BenchMeshEntry e;
      e.name = stemOf(meshPaths[i]);
      e.mesh = bench::decimateMesh(*m, target);
      e.mesh.name = e.name;
      e.mesh.albedo = glm::vec3(0.8f);
      config.meshes.push_back(std::move(e));
    }
    config.heroes = {0};
  }
  std::error_code ec;
  fs::create_directories(outDir, ec);
  if (ec || !fs::is_directory(outDir)) {
    std::cerr << "penumbra-bench accuracy: cannot create output directory " << outDir << ": "
              << ec.message() << "\n";
    return 2;
  }
  auto tables = bench::runAccuracy(config);
  if (!tables) {
    std::cerr << "penumbra-bench accuracy: " << tables.status().message() << "\n";
    return tables.status().exitCode();
  }
  for (const auto& t : *tables) {
    const fs::path p = fs::path(outDir) / (t.file + ".csv");
    std::ofstream csv(p);
    csv << bench::accuracyCsvHeader() << "\n";
    for (const auto& r : t.rows) csv << bench::accuracyCsvLine(r) << "\n";
    if (!csv) {
      std::cerr << "penumbra-bench accuracy: cannot write " << p << "\n";
      return 2;
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  writeSummary(outDir, *tables, quick, seconds);
  if (plots) {
    // Debian's python3-matplotlib lives under /usr/bin/python3 whatever python3 the PATH finds.
    const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    const std::string cmd = python + " '" + plotScript().string() + "' '" + outDir + "'";
    if (std::system(cmd.c_str()) != 0) {
      std::cerr
          << "penumbra-bench accuracy: plotting failed (" << cmd
          << "); CSVs and summary.md are written. Install python3-matplotlib or pass --no-plots\n";
      return 4;
    }
  }
  std::fprintf(stderr, "penumbra-bench accuracy: done in %.1f s; results in %s\n", seconds,
               outDir.c_str());
  return 0;
}

}  // namespace

#ifndef PENUMBRA_REVISION
#define PENUMBRA_REVISION "unknown"
#endif

int main(int argc, char** argv) {
  // One line and exit class 4 for an exception escaping a worker thread or a noexcept frame.
  std::set_terminate([] {
    std::fprintf(stderr, "penumbra-bench: internal error: uncaught exception\n");
    std::_Exit(4);
  });
  CLI::App app{"penumbra-bench: what accuracy costs in time"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "penumbra-bench " PENUMBRA_VERSION " (" PENUMBRA_REVISION ")");
  auto* acc =
      app.add_subcommand("accuracy", "error against bake/frame time for every quality knob");
  std::string scene, out = "accuracy", data;
  bool quick = false, noPlots = false;
  int runs = 3, threads = 0;
  std::size_t vertices = 0;
  acc->add_option(
      "--scene", scene,
      "scene file (SCENE.json, docs/SCENE.md): bench its objects (SH and PRT knobs), heroes "
      "(wavelet knobs) and maps instead of the default assets");
  acc->add_flag("--quick", quick, "small sizes: under two minutes");
  acc->add_option("--out", out, "output directory (CSV per knob, PNG plots, summary.md)");
  acc->add_option("--data", data,
                  "shared data dir: adds the strong-sun, single-texel maps and bunny, teapot");
  acc->add_option("--runs", runs, "timing repetitions (median; at least 3)");
  acc->add_option("--threads", threads, "bake/relight threads (0: all)");
  acc->add_option("--vertices", vertices, "decimate meshes to about this many vertices");
  acc->add_flag("--no-plots", noPlots, "skip the PNG plots");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;
  }
  // The output directory before minutes of measuring: it may exist only as a directory.
  std::error_code ec;
  if (std::filesystem::exists(out, ec) && !std::filesystem::is_directory(out, ec)) {
    std::fprintf(stderr, "penumbra-bench: --out %s exists and is not a directory\n", out.c_str());
    return 2;
  }
  try {
    return runAccuracyCommand(scene, quick, out, data, runs, threads, !noPlots, vertices);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "penumbra-bench: out of memory\n");
    return 4;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "penumbra-bench: internal error: %s\n", e.what());
    return 4;
  } catch (...) {
    std::fprintf(stderr, "penumbra-bench: internal error: unknown exception\n");
    return 4;
  }
}
