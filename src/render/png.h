// PNG files of RGB8 images (8 bits per channel; RGBA when the image has an alpha channel),
// via libpng.
#pragma once

#include <string>

#include "render/image.h"

namespace curious::render {

// Writes `image` to `path`. Throws std::runtime_error with a one-line message naming the
// path when the image is inconsistent or the file cannot be written.
void write_png(const Image& image, const std::string& path);

// Reads a PNG file of any colour type, converted to RGB8. Throws std::runtime_error with a
// one-line message naming the path on failure.
Image read_png(const std::string& path);

}  // namespace curious::render
