// Dependency files in the format Make and Ninja read (`target: deps`), listing every input file.
#include "depfile.h"

#include "cli_common.h"

#include <penumbra/bake/atomic_file.h>
#include <penumbra/bake/input_file.h>

#include <nlohmann/json.hpp>

#include <filesystem>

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

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Decodes %XX escapes of a glTF URI (a malformed escape stays as written, as tinygltf leaves it).
std::string decodeUri(const std::string& uri) {
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && hexValue(uri[i + 1]) >= 0 &&
        hexValue(uri[i + 2]) >= 0) {
      out += char(hexValue(uri[i + 1]) * 16 + hexValue(uri[i + 2]));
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
  // Through the guarded reader: the input may be anything a user typed (a FIFO, /dev/zero).
  std::string text;
  if (!bake::readInputFile(input, &text)) return files;
  const nlohmann::json doc = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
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
  return writeText(depfile, text);  // "-": standard output
}

}  // namespace penumbra::cli
