// Reading a PNG a program under test wrote, as 8-bit RGB (stb_image; link penumbra_stb_impl).
#pragma once

#include <stb_image.h>

#include <cstddef>
#include <string>
#include <vector>

namespace penumbra::test {

struct Png {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;  // row 0 = top
  const unsigned char* at(int x, int y) const {
    return &rgb[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3];
  }
};

// Empty (width 0) when the file is missing or not an image.
inline Png loadPng(const std::string& path) {
  Png p;
  int channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &p.width, &p.height, &channels, 3);
  if (data) {
    p.rgb.assign(data, data + std::size_t(p.width) * std::size_t(p.height) * 3);
    stbi_image_free(data);
  }
  return p;
}

}  // namespace penumbra::test
