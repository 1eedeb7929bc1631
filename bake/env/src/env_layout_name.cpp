// Command-line names of the environment-map layouts (env_loader.h).
#include <penumbra/bake/env_loader.h>

namespace penumbra::bake {

namespace {
struct Named {
  EnvLayout layout;
  const char* name;
};
constexpr Named kNames[] = {{EnvLayout::kAuto, "auto"},     {EnvLayout::kEquirect, "equirect"},
                            {EnvLayout::kHCross, "hcross"}, {EnvLayout::kVCross, "vcross"},
                            {EnvLayout::kProbe, "probe"},   {EnvLayout::kFaces, "faces"}};
}  // namespace

bool parseEnvLayout(const std::string& name, EnvLayout* out) {
  for (const Named& n : kNames) {
    if (name == n.name) {
      *out = n.layout;
      return true;
    }
  }
  return false;
}

const char* envLayoutName(EnvLayout layout) {
  for (const Named& n : kNames) {
    if (n.layout == layout) return n.name;
  }
  return "?";
}

}  // namespace penumbra::bake
