// An RGBA8 image, top row first, and its PNG files (libpng).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace quadsim::render {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4, top row first

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(static_cast<std::size_t>(w) * h * 4, 0) {}
  std::uint8_t* pixel(int x, int y) { return &rgba[(static_cast<std::size_t>(y) * width + x) * 4]; }
  const std::uint8_t* pixel(int x, int y) const { return &rgba[(static_cast<std::size_t>(y) * width + x) * 4]; }
};

// FNV-1a 64 of size and pixels, for determinism checks.
std::uint64_t image_hash(const Image& image);

// Throws std::runtime_error naming the file when it cannot be written or read;
// write_png never writes through a symbolic link (app::OutputError, exit 6).
void write_png(const std::filesystem::path& file, const Image& image);
Image read_png(const std::filesystem::path& file);

// Images side by side, top-aligned, gap_px of background between them.
Image hstack(const std::vector<Image>& images, int gap_px, const std::uint8_t background_rgba[4]);

// Box filter: each factor x factor block of source (an RGBA image factor
// times out's size, top row first) becomes one pixel of out, rounded to nearest.
void downsample(const std::vector<std::uint8_t>& source, int factor, Image& out);

}  // namespace quadsim::render
