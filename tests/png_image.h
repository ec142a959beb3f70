// Test support: a PNG file decoded to 8-bit RGB with libpng's simplified API, and a count
// of its pixels near a colour.
#pragma once

#include <png.h>

#include <cstdlib>
#include <string>
#include <vector>

namespace tl::testing {

struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
  // Pixels within tol (each channel) of the colour.
  int Count(int r, int g, int b, int tol) const {
    int n = 0;
    for (size_t i = 0; i + 2 < rgb.size(); i += 3) {
      n += std::abs(rgb[i] - r) <= tol && std::abs(rgb[i + 1] - g) <= tol && std::abs(rgb[i + 2] - b) <= tol;
    }
    return n;
  }
};

// False when path is not a readable PNG.
inline bool DecodePng(const std::string& path, Image* img) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) return false;
  png.format = PNG_FORMAT_RGB;
  img->width = static_cast<int>(png.width);
  img->height = static_cast<int>(png.height);
  img->rgb.resize(PNG_IMAGE_SIZE(png));
  return png_image_finish_read(&png, nullptr, img->rgb.data(), 0, nullptr) != 0;
}

}  // namespace tl::testing
