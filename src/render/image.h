// An RGB8 picture as the renderer produces it and the PNG writer takes it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace curious::render {

// Pixels row-major, top row first (as seen on screen, unlike OpenGL's bottom-up rows),
// three bytes (red, green, blue) per pixel: rgb.size() == 3 * width * height.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
  // Opacity per pixel (0 transparent, 255 opaque), for pictures with a transparent
  // background; empty: opaque everywhere.
  std::vector<std::uint8_t> alpha;

  std::size_t pixel_count() const {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
};

}  // namespace curious::render
