#include "render/png.h"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace curious::render {

// libpng's simplified API (png_image) reports errors through the struct instead of a
// longjmp, so no setjmp is needed around C++ objects.

void write_png(const Image& image, const std::string& path) {
  if (image.width <= 0 || image.height <= 0 || image.rgb.size() != 3 * image.pixel_count() ||
      (!image.alpha.empty() && image.alpha.size() != image.pixel_count())) {
    throw std::runtime_error("cannot write '" + path + "': image is " +
                             std::to_string(image.width) + "x" + std::to_string(image.height) +
                             " with " + std::to_string(image.rgb.size()) + " bytes");
  }
  // Open the file ourselves: libpng's message for a failed open does not say why.
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) {
    throw std::runtime_error("cannot write '" + path + "': " + std::strerror(errno));
  }
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  // With an alpha channel, RGBA: the background transparent where nothing was drawn.
  std::vector<std::uint8_t> rgba;
  if (!image.alpha.empty()) {
    rgba.resize(4 * image.pixel_count());
    for (std::size_t p = 0; p < image.pixel_count(); ++p) {
      for (std::size_t c = 0; c < 3; ++c) rgba[4 * p + c] = image.rgb[3 * p + c];
      rgba[4 * p + 3] = image.alpha[p];
    }
  }
  png.format = image.alpha.empty() ? PNG_FORMAT_RGB : PNG_FORMAT_RGBA;
  const int ok =
      image.alpha.empty()
          ? png_image_write_to_stdio(&png, file, 0, image.rgb.data(), 3 * image.width, nullptr)
          : png_image_write_to_stdio(&png, file, 0, rgba.data(), 4 * image.width, nullptr);
  const std::string message = png.message;
  png_image_free(&png);
  const bool closed = std::fclose(file) == 0;
  if (!ok || !closed) {
    std::remove(path.c_str());
    throw std::runtime_error("cannot write '" + path +
                             "': " + (ok ? std::string("closing failed") : message));
  }
}

Image read_png(const std::string& path) {
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) {
    const std::string message = png.message;
    png_image_free(&png);
    throw std::runtime_error("cannot read '" + path + "': " + message);
  }
  png.format = PNG_FORMAT_RGB;
  Image image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.rgb.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, image.rgb.data(), 3 * image.width, nullptr)) {
    const std::string message = png.message;
    png_image_free(&png);
    throw std::runtime_error("cannot read '" + path + "': " + message);
  }
  return image;
}

}  // namespace curious::render
