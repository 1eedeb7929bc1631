// Dependency files in the format Make and Ninja read (`target: deps`), listing every input file.
#include "depfile.h"

#include <penumbra/bake/atomic_file.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace penumbra::cli {
namespace {

std::string escape(const std::string& path) {
  std::string out;
  for (char c : path) {
    if (c == ' ' || c == '#') out += '\\';
    if (c == '$') out += '$';
    out += c;
  }
  return out;
}

// Decodes %XX escapes of a glTF URI.
std::string decodeUri(const std::string& uri) {
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size()) {
      out += char(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

}  // namespace

std::vector<std::string> inputFilesOf(const std::string& input) {
  std::vector<std::string> files{input};
  const std::filesystem::path p(input);
  if (p.extension() != ".gltf") return files;
  std::ifstream in(input);
  const nlohmann::json doc = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded() || !doc.is_object()) return files;
  for (const char* key : {"buffers", "images"}) {
    if (!doc.contains(key) || !doc[key].is_array()) continue;
    for (const auto& item : doc[key]) {
      if (!item.is_object() || !item.contains("uri") || !item["uri"].is_string()) continue;
      const std::string uri = item["uri"].get<std::string>();
      if (uri.rfind("data:", 0) == 0) continue;
      files.push_back((p.parent_path() / decodeUri(uri)).string());
    }
  }
  return files;
}

core::Status writeDepfile(const std::string& depfile, const std::string& target,
                          const std::vector<std::string>& inputs) {
  std::string text = escape(target) + ":";
  for (const std::string& f : inputs) text += " " + escape(f);
  text += "\n";
  return bake::writeFileAtomic(depfile, text);
}

}  // namespace penumbra::cli
