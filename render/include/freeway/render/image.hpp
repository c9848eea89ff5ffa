#pragma once
/// RGB images and PNG files.

#include <cstdint>
#include <string>
#include <vector>

namespace freeway::render {

/// An 8-bit RGB colour.
struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};

/// An 8-bit RGB image, rows top to bottom.
struct Image {
  int width = 0;                     ///< pixels
  int height = 0;                    ///< pixels
  std::vector<std::uint8_t> pixels;  ///< width * height * 3 bytes

  Image() = default;
  /// A w x h image filled with `fill`.
  Image(int w, int h, Rgb fill = {});
  /// The pixel in column x, row y (row 0 at the top); no bounds check.
  Rgb at(int x, int y) const;
  /// Sets the pixel in column x, row y; no bounds check.
  void set(int x, int y, Rgb c);
  /// Reverses the row order (OpenGL's glReadPixels returns rows bottom-up).
  void flip_rows();
};

/// Writes the image as PNG; throws std::runtime_error naming the path on failure.
void write_png(const std::string& path, const Image& image);
/// Reads an RGB PNG (for tests and tools); throws std::runtime_error on failure.
Image read_png(const std::string& path);

}  // namespace freeway::render
