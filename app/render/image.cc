#include "app/render/image.h"

#include <png.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "app/outputs/output_file.h"

namespace quadsim::render {

std::uint64_t image_hash(const Image& image) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](std::uint8_t b) {
    h ^= b;
    h *= 1099511628211ull;
  };
  for (int shift = 0; shift < 32; shift += 8) {
    mix(static_cast<std::uint8_t>(image.width >> shift));
    mix(static_cast<std::uint8_t>(image.height >> shift));
  }
  for (std::uint8_t b : image.rgba) mix(b);
  return h;
}

void write_png(const std::filesystem::path& file, const Image& image) {
  // Encoded in memory, then written without following a link (app/outputs/output_file.h):
  // libpng's own fopen would write through a link planted at the name.
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGBA;
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&png, nullptr, &size, 0, image.rgba.data(), 0, nullptr))
    throw app::OutputError("cannot encode PNG '" + file.string() + "': " + png.message);
  std::string bytes(size, '\0');
  if (!png_image_write_to_memory(&png, bytes.data(), &size, 0, image.rgba.data(), 0, nullptr))
    throw app::OutputError("cannot encode PNG '" + file.string() + "': " + png.message);
  bytes.resize(size);
  app::write_file(file, bytes);
}

Image read_png(const std::filesystem::path& file) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, file.c_str()))
    throw std::runtime_error("cannot read PNG '" + file.string() + "': " + png.message);
  png.format = PNG_FORMAT_RGBA;
  Image image(static_cast<int>(png.width), static_cast<int>(png.height));
  if (!png_image_finish_read(&png, nullptr, image.rgba.data(), 0, nullptr))
    throw std::runtime_error("cannot read PNG '" + file.string() + "': " + png.message);
  return image;
}

Image hstack(const std::vector<Image>& images, int gap_px, const std::uint8_t background_rgba[4]) {
  int width = 0;
  int height = 0;
  for (const Image& im : images) {
    width += im.width;
    height = std::max(height, im.height);
  }
  if (!images.empty()) width += gap_px * static_cast<int>(images.size() - 1);
  Image out(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) std::memcpy(out.pixel(x, y), background_rgba, 4);
  int x0 = 0;
  for (const Image& im : images) {
    for (int y = 0; y < im.height; ++y) std::memcpy(out.pixel(x0, y), im.pixel(0, y), static_cast<std::size_t>(im.width) * 4);
    x0 += im.width + gap_px;
  }
  return out;
}

void downsample(const std::vector<std::uint8_t>& source, int factor, Image& out) {
  const int source_width = out.width * factor;
  const int samples = factor * factor;
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      int sum[4] = {0, 0, 0, 0};
      for (int dy = 0; dy < factor; ++dy) {
        const std::uint8_t* row =
            source.data() + (static_cast<std::size_t>(y * factor + dy) * source_width + x * factor) * 4;
        for (int dx = 0; dx < factor * 4; ++dx) sum[dx % 4] += row[dx];
      }
      std::uint8_t* px = out.pixel(x, y);
      for (int c = 0; c < 4; ++c) px[c] = static_cast<std::uint8_t>((sum[c] + samples / 2) / samples);
    }
  }
}

}  // namespace quadsim::render
