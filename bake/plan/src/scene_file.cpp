// Scene file parser (docs/SCENE.md): nlohmann::json DOM, validated key by key so that every error
// names the offending key as a JSON pointer (RFC 6901).
#include <penumbra/bake/scene_file.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace penumbra::bake {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// Thrown inside the parser only; parseScene turns it into a Status.
struct SceneError {
  std::string pointer;
  std::string message;
};

std::string escapePointerToken(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

std::string child(const std::string& ptr, const std::string& key) {
  return ptr + "/" + escapePointerToken(key);
}
std::string child(const std::string& ptr, std::size_t i) { return ptr + "/" + std::to_string(i); }

[[noreturn]] void fail(const std::string& ptr, const std::string& message) {
  throw SceneError{ptr.empty() ? std::string("/") : ptr, message};
}

void expectObject(const json& j, const std::string& ptr, const std::set<std::string>& allowed) {
  if (!j.is_object()) fail(ptr, "must be an object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (allowed.count(it.key())) continue;
    std::string list;
    for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
    fail(child(ptr, it.key()), "unknown key (expected one of: " + list + ")");
  }
}

int getInt(const json& obj, const std::string& ptr, const char* key, int lo, int hi, int def) {
  auto it = obj.find(key);
  if (it == obj.end()) return def;
  const std::string msg = "must be an integer in " + std::to_string(lo) + ".." + std::to_string(hi);
  if (!it->is_number_integer() && !it->is_number_unsigned()) {
    // 4.0 is an integer written as a float; accept it, reject 4.5.
    if (!it->is_number_float()) fail(child(ptr, key), msg);
    const double d = it->get<double>();
    if (!(d == std::floor(d)) || d < lo || d > hi) fail(child(ptr, key), msg);
    return int(d);
  }
  if (it->is_number_unsigned()) {
    const auto u = it->get<std::uint64_t>();
    if (u > std::uint64_t(hi) || (lo > 0 && u < std::uint64_t(lo))) fail(child(ptr, key), msg);
    return int(u);
  }
  const auto v = it->get<std::int64_t>();
  if (v < lo || v > hi) fail(child(ptr, key), msg);
  return int(v);
}

double getNumber(const json& j, const std::string& ptr) {
  if (!j.is_number()) fail(ptr, "must be a number");
  const double d = j.get<double>();
  if (!std::isfinite(d)) fail(ptr, "must be finite");
  return d;
}

std::string getString(const json& obj, const std::string& ptr, const char* key, bool required,
                      const std::string& def = {}) {
  auto it = obj.find(key);
  if (it == obj.end()) {
    if (required) fail(child(ptr, key), "is required");
    return def;
  }
  if (!it->is_string()) fail(child(ptr, key), "must be a string");
  std::string s = it->get<std::string>();
  if (s.empty()) fail(child(ptr, key), "must not be empty");
  return s;
}

bool getBool(const json& obj, const std::string& ptr, const char* key, bool def) {
  auto it = obj.find(key);
  if (it == obj.end()) return def;
  if (!it->is_boolean()) fail(child(ptr, key), "must be true or false");
  return it->get<bool>();
}

std::vector<double> getNumbers(const json& j, const std::string& ptr, std::size_t n) {
  if (!j.is_array() || j.size() != n)
    fail(ptr, "must be an array of " + std::to_string(n) + " numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(getNumber(j[i], child(ptr, i)));
  return out;
}

void checkName(const std::string& name, const std::string& ptr) {
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) fail(ptr, "must use only letters, digits, '_', '-' and '.' (it names output files)");
  }
  if (name == "." || name == "..") fail(ptr, "must not be '.' or '..'");
}

std::string resolvePath(const std::string& p, const fs::path& base) {
  fs::path path(p);
  if (path.is_relative()) path = base / path;
  return path.lexically_normal().string();
}

glm::dmat4 parseTransform(const json& t, const std::string& ptr) {
  expectObject(t, ptr, {"matrix", "translation", "rotation", "scale"});
  if (t.contains("matrix")) {
    if (t.contains("translation") || t.contains("rotation") || t.contains("scale"))
      fail(child(ptr, "matrix"), "cannot be combined with translation/rotation/scale");
    const std::vector<double> m = getNumbers(t["matrix"], child(ptr, "matrix"), 16);
    glm::dmat4 out;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) out[c][r] = m[std::size_t(c * 4 + r)];
    if (out[0][3] != 0 || out[1][3] != 0 || out[2][3] != 0 || out[3][3] != 1)
      fail(child(ptr, "matrix"), "must be affine (bottom row 0 0 0 1; column-major as glTF)");
    const glm::dmat3 lin(out);
    if (!(std::abs(glm::determinant(lin)) > 1e-12)) fail(child(ptr, "matrix"), "is singular");
    return out;
  }
  glm::dvec3 tr(0), sc(1);
  glm::dquat q(1, 0, 0, 0);
  if (t.contains("translation")) {
    const auto v = getNumbers(t["translation"], child(ptr, "translation"), 3);
    tr = {v[0], v[1], v[2]};
  }
  if (t.contains("rotation")) {
    const auto v = getNumbers(t["rotation"], child(ptr, "rotation"), 4);
    const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
    if (std::abs(len - 1.0) > 1e-3)
      fail(child(ptr, "rotation"),
           "must be a unit quaternion [x, y, z, w] (length is " + std::to_string(len) + ")");
    q = glm::dquat(v[3] / len, v[0] / len, v[1] / len, v[2] / len);
  }
  if (t.contains("scale")) {
    const auto v = getNumbers(t["scale"], child(ptr, "scale"), 3);
    for (int i = 0; i < 3; ++i)
      if (!(v[std::size_t(i)] > 0))
        fail(child(child(ptr, "scale"), std::size_t(i)),
             "must be positive (mirroring flips faces)");
    sc = {v[0], v[1], v[2]};
  }
  return glm::translate(glm::dmat4(1.0), tr) * glm::mat4_cast(q) * glm::scale(glm::dmat4(1.0), sc);
}

// An effect given as `true` takes every default; an object sets some of them.
const json& effectBody(const json& e, const std::string& ptr, const json& empty) {
  if (e.is_boolean()) {
    if (!e.get<bool>()) fail(ptr, "must be an object or true (leave the key out to disable)");
    return empty;
  }
  if (!e.is_object()) fail(ptr, "must be an object or true");
  return e;
}

// "refine": false | true | {"tolerance": t, "max_vertices": n, "min_edge": f}.
ReceiverRefinement parseRefine(const json& body, const std::string& ptr) {
  ReceiverRefinement r;
  const auto it = body.find("refine");
  if (it == body.end()) return r;
  const std::string p = child(ptr, "refine");
  if (it->is_boolean()) {
    r.enabled = it->get<bool>();
    return r;
  }
  expectObject(*it, p, {"tolerance", "max_vertices", "min_edge"});
  if (it->contains("tolerance")) {
    const std::string q = child(p, "tolerance");
    const double t = getNumber((*it)["tolerance"], q);
    if (!(t > 0 && t <= 1)) fail(q, "must be a number in (0, 1]");
    r.tolerance = t;
  }
  r.maxVertices = getInt(*it, p, "max_vertices", 8, 4000000, r.maxVertices);
  if (it->contains("min_edge")) {
    const std::string q = child(p, "min_edge");
    const double e = getNumber((*it)["min_edge"], q);
    if (!(e > 0 && e <= 1)) fail(q, "must be a number in (0, 1] (of the receiver's diagonal)");
    r.minEdge = e;
  }
  return r;
}

SceneEffects parseEffects(const json& e, const std::string& ptr, bool hero) {
  SceneEffects out;
  expectObject(e, ptr, {"irradiance", "shadowed", "interreflected", "all-frequency", "glossy"});
  const json empty = json::object();
  if (e.contains("irradiance")) {
    const std::string p = child(ptr, "irradiance");
    effectBody(e["irradiance"], p, empty);
    if (!effectBody(e["irradiance"], p, empty).empty()) fail(p, "takes no settings");
    if (e.size() > 1)
      fail(p,
           "means irradiance only: it cannot be combined with other effects (every object "
           "gets SH irradiance at run time anyway)");
    return out;
  }
  if (e.empty()) fail(ptr, "must name at least one effect (or leave \"effects\" out)");
  if (e.contains("shadowed")) {
    const std::string p = child(ptr, "shadowed");
    const json& b = effectBody(e["shadowed"], p, empty);
    expectObject(b, p, {"order", "rays", "refine"});
    ShadowedEffect s;
    s.order = getInt(b, p, "order", 2, 8, s.order);
    s.rays = getInt(b, p, "rays", 16, 65536, s.rays);
    s.refine = parseRefine(b, p);
    out.shadowed = s;
  }
  if (e.contains("interreflected")) {
    const std::string p = child(ptr, "interreflected");
    const json& b = effectBody(e["interreflected"], p, empty);
    expectObject(b, p, {"order", "rays", "bounces", "stop_fraction", "refine"});
    InterreflectedEffect s;
    s.refine = parseRefine(b, p);
    s.order = getInt(b, p, "order", 2, 8, s.order);
    s.rays = getInt(b, p, "rays", 16, 65536, s.rays);
    s.bounces = getInt(b, p, "bounces", 1, 16, s.bounces);
    if (b.contains("stop_fraction")) {
      const std::string q = child(p, "stop_fraction");
      const double f = getNumber(b["stop_fraction"], q);
      if (!(f > 0 && f < 1)) fail(q, "must be a number in (0, 1)");
      s.stopFraction = f;
    }
    out.interreflected = s;
  }
  if (e.contains("all-frequency")) {
    const std::string p = child(ptr, "all-frequency");
    if (!hero) fail(p, "is for hero objects only (set \"hero\": true on this object)");
    const json& b = effectBody(e["all-frequency"], p, empty);
    expectObject(b, p, {"cube", "bits", "rays_per_texel"});
    AllFrequencyEffect s;
    s.cube = getInt(b, p, "cube", 8, 64, s.cube);
    if ((s.cube & (s.cube - 1)) != 0) fail(child(p, "cube"), "must be a power of two in 8..64");
    s.bits = getInt(b, p, "bits", 6, 8, s.bits);
    s.raysPerTexel = getInt(b, p, "rays_per_texel", 1, 64, s.raysPerTexel);
    out.allFrequency = s;
  }
  if (e.contains("glossy")) {
    const std::string p = child(ptr, "glossy");
    if (!out.shadowed && !out.interreflected)
      fail(p,
           "needs \"shadowed\" or \"interreflected\" on the same object (it is baked with "
           "their rays)");
    const json& b = effectBody(e["glossy"], p, empty);
    expectObject(
        b, p,
        {"brdf", "exponent", "roughness", "specular", "order", "clusters", "vectors", "weights"});
    GlossyEffect g;
    g.brdf = getString(b, p, "brdf", false, g.brdf);
    if (g.brdf != "phong" && g.brdf != "ggx")
      fail(child(p, "brdf"), "must be \"phong\" or \"ggx\"");
    if (b.contains("exponent")) {
      if (g.brdf != "phong") fail(child(p, "exponent"), "is for \"brdf\": \"phong\"");
      g.exponent = getNumber(b["exponent"], child(p, "exponent"));
      if (!(g.exponent >= 0 && g.exponent <= 1e5))
        fail(child(p, "exponent"), "must be a number in [0, 100000]");
    }
    if (b.contains("roughness")) {
      if (g.brdf != "ggx") fail(child(p, "roughness"), "is for \"brdf\": \"ggx\"");
      g.roughness = getNumber(b["roughness"], child(p, "roughness"));
      if (!(g.roughness >= 0.02 && g.roughness <= 1))
        fail(child(p, "roughness"), "must be a number in [0.02, 1] (GGX alpha)");
    }
    if (b.contains("specular")) {
      const std::string q = child(p, "specular");
      const auto a = getNumbers(b["specular"], q, 3);
      for (std::size_t k = 0; k < 3; ++k)
        if (!(a[k] >= 0 && a[k] <= 1)) fail(child(q, k), "must lie in [0, 1] (linear)");
      g.specular = glm::vec3(float(a[0]), float(a[1]), float(a[2]));
    }
    const int shOrder = out.interreflected ? out.interreflected->order : out.shadowed->order;
    g.order = getInt(b, p, "order", 2, 6, std::min(shOrder, 6));
    if (g.order > shOrder)
      fail(child(p, "order"), "must not exceed the order of the object's SH effect (" +
                                  std::to_string(shOrder) + "): the bounces are gathered at it");
    g.clusters = getInt(b, p, "clusters", 0, 65536, g.clusters);
    g.vectors = getInt(b, p, "vectors", 0, 64, g.vectors);
    const std::string w = getString(b, p, "weights", false, "int16");
    if (w != "int16" && w != "float32")
      fail(child(p, "weights"), "must be \"int16\" or \"float32\"");
    g.int16Weights = w == "int16";
    out.glossy = g;
  }
  return out;
}

// The editor's "lighting" (docs/SCENE.md): checked so a hand edit fails here, never baked.
void checkLighting(const json& l, const SceneDesc& scene) {
  const std::string p = "/lighting";
  expectObject(l, p, {"environment", "map", "rotation_y_deg", "exposure_ev", "tone", "overrides"});
  if (l.contains("environment") && l.contains("map"))
    fail(p, "give \"environment\" or \"map\", not both");
  if (l.contains("environment")) {
    const std::string e = getString(l, p, "environment", true);
    bool known = false;
    for (const SceneEnvironment& env : scene.environments) known = known || env.name == e;
    if (!known) fail(child(p, "environment"), "no environment named '" + e + "'");
  }
  if (l.contains("map") && getString(l, p, "map", true).empty())
    fail(child(p, "map"), "must not be empty");
  for (const char* key : {"rotation_y_deg", "exposure_ev"})
    if (l.contains(key)) getNumber(l[key], child(p, key));
  static const std::set<std::string> tones = {"aces", "reinhard", "clamp"};
  if (l.contains("tone") && !tones.count(getString(l, p, "tone", true)))
    fail(child(p, "tone"), "must be aces, reinhard or clamp");
  if (!l.contains("overrides")) return;
  const json& o = l["overrides"];
  const std::string po = child(p, "overrides");
  if (!o.is_object()) fail(po, "must be an object");
  for (auto it = o.begin(); it != o.end(); ++it) {
    const std::string name = it.key().substr(0, it.key().find('/'));  // "object" or "object/part"
    bool known = false;
    for (const SceneObject& obj : scene.objects) known = known || obj.name == name;
    if (!known) fail(child(po, it.key()), "no object named '" + name + "'");
    const std::string v = it->is_string() ? it->get<std::string>() : "";
    std::size_t used = 0;
    bool ok = v == "default" || v == "auto";
    for (const char* kind : {"sh ", "wavelet ", "triple "})
      if (!ok && v.rfind(kind, 0) == 0) {
        const std::string n = v.substr(std::string(kind).size());
        ok = !n.empty() && n.find_first_not_of("0123456789") == std::string::npos && n.size() < 9 &&
             std::stoi(n, &used) >= 1;
      }
    if (!ok)
      fail(child(po, it.key()),
           "must be \"default\", \"auto\", \"sh N\", \"wavelet K\" or \"triple K\"");
  }
}

SceneDesc parseDocument(const json& doc, const std::string& sceneFile) {
  SceneDesc scene;
  scene.file = sceneFile;
  const fs::path base = fs::path(sceneFile).parent_path();
  expectObject(doc, "",
               {"$schema", "version", "name", "seed", "objects", "environments", "lighting"});
  if (!doc.contains("version")) fail("/version", "is required (1)");
  if (getInt(doc, "", "version", 1, 1, 1) != 1) fail("/version", "must be 1");
  scene.name = getString(doc, "", "name", false, fs::path(sceneFile).stem().string());
  if (doc.contains("seed")) {
    const json& s = doc["seed"];
    if (!s.is_number_unsigned() && !(s.is_number_integer() && s.get<std::int64_t>() >= 0))
      fail("/seed", "must be a non-negative integer");
    scene.seed = s.get<std::uint64_t>();
  }

  if (!doc.contains("environments")) fail("/environments", "is required (at least one map)");
  const json& envs = doc["environments"];
  if (!envs.is_array() || envs.empty())
    fail("/environments", "must be a non-empty array of environment maps");
  std::set<std::string> envNames;
  for (std::size_t i = 0; i < envs.size(); ++i) {
    const std::string p = child("/environments", i);
    expectObject(envs[i], p, {"name", "map", "sh", "layout", "clamp_negative"});
    SceneEnvironment env;
    env.cmgenSh = envs[i].contains("sh");
    if (env.cmgenSh == envs[i].contains("map"))
      fail(p, "needs exactly one of \"map\" (an environment map) and \"sh\" (cmgen's sh.txt)");
    for (const char* key : {"layout", "clamp_negative"})
      if (env.cmgenSh && envs[i].contains(key))
        fail(child(p, key), "applies to \"map\" only, not to \"sh\"");
    env.pathAsWritten = getString(envs[i], p, env.cmgenSh ? "sh" : "map", true);
    env.path = resolvePath(env.pathAsWritten, base);
    env.name = getString(envs[i], p, "name", false, fs::path(env.pathAsWritten).stem().string());
    checkName(env.name, child(p, "name"));
    if (!envNames.insert(env.name).second)
      fail(child(p, "name"), "'" + env.name + "' is already used by another environment");
    env.layout = getString(envs[i], p, "layout", false, "auto");
    static const std::set<std::string> layouts = {"auto",   "equirect", "hcross",
                                                  "vcross", "probe",    "faces"};
    if (!layouts.count(env.layout))
      fail(child(p, "layout"), "must be one of auto, equirect, hcross, vcross, probe, faces");
    env.clampNegative = getBool(envs[i], p, "clamp_negative", false);
    scene.environments.push_back(env);
  }

  if (!doc.contains("objects")) fail("/objects", "is required");
  const json& objs = doc["objects"];
  if (!objs.is_array() || objs.empty()) fail("/objects", "must be a non-empty array of objects");
  std::set<std::string> names;
  for (std::size_t i = 0; i < objs.size(); ++i) {
    const std::string p = child("/objects", i);
    expectObject(
        objs[i], p,
        {"name", "mesh", "node", "transform", "albedo", "hero", "subdivide_to", "effects"});
    const json& o = objs[i];
    SceneObject obj;
    obj.name = getString(o, p, "name", true);
    checkName(obj.name, child(p, "name"));
    if (!names.insert(obj.name).second)
      fail(child(p, "name"), "'" + obj.name + "' is already used by another object");
    obj.meshAsWritten = getString(o, p, "mesh", true);
    obj.mesh = resolvePath(obj.meshAsWritten, base);
    if (o.contains("node")) obj.node = getString(o, p, "node", true);
    if (o.contains("transform"))
      obj.transform = parseTransform(o["transform"], child(p, "transform"));
    if (o.contains("albedo")) {
      const std::string q = child(p, "albedo");
      const auto a = getNumbers(o["albedo"], q, 3);
      for (std::size_t c = 0; c < 3; ++c)
        if (!(a[c] >= 0 && a[c] <= 1)) fail(child(q, c), "must lie in [0, 1] (linear albedo)");
      obj.albedo = glm::vec3(float(a[0]), float(a[1]), float(a[2]));
    }
    obj.hero = getBool(o, p, "hero", false);
    obj.subdivideTo = std::size_t(getInt(o, p, "subdivide_to", 0, 4000000, 0));
    if (o.contains("effects"))
      obj.effects = parseEffects(o["effects"], child(p, "effects"), obj.hero);
    scene.objects.push_back(std::move(obj));
  }
  if (doc.contains("lighting")) checkLighting(doc["lighting"], scene);
  return scene;
}

}  // namespace

core::Expected<SceneDesc> parseScene(const std::string& text, const std::string& sceneFile) {
  const std::string& label = sceneFile;
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    // e.byte is 1-based and points just past the problem.
    return core::Status::invalid(label + ": not valid JSON at byte " + std::to_string(e.byte) +
                                 ": " + e.what());
  } catch (const std::exception& e) {
    return core::Status::invalid(label + ": not valid JSON: " + e.what());
  }
  try {
    return parseDocument(doc, sceneFile);
  } catch (const SceneError& e) {
    return core::Status::invalid(label + ": " + e.pointer + ": " + e.message);
  } catch (const std::exception& e) {
    return core::Status::invalid(label + ": " + e.what());
  }
}

core::Expected<SceneDesc> loadScene(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::Status::io(path + ": cannot open the scene file");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) return core::Status::io(path + ": read error");
  return parseScene(s.str(), path);
}

}  // namespace penumbra::bake
