// Text drawn into an Image through FreeType: a real outline font (DejaVu Sans
// Mono from Debian's fonts-dejavu-core), anti-aliased, with descenders.
// Mono because the overlay's numbers change every frame: fixed advances keep
// the columns of the command and measured lines from jittering.
//
//   const Font font(find_font_file(), 16);
//   font.draw(image, 8, 8, "gait trot", white);   // top-left of the line box at (8, 8)
//
// Coordinates are image pixels, x right, y down (row 0 is the top). The text
// is UTF-8; a character the font lacks draws as the font's missing glyph.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "app/render/image.h"

namespace quadsim::render {

// The overlay font file: $QUADSIM_FONT when set, else DejaVuSansMono.ttf in
// the Debian (then other distributions') font directories. Throws InputError
// naming what it looked for and the package to install when none exists.
std::filesystem::path find_font_file();

class Font {
 public:
  // size_px: the em size in pixels (a capital is about 0.73 of it). Throws
  // InputError when the file cannot be read as a font, std::invalid_argument
  // when size_px is not in [kMinSize_px, kMaxSize_px].
  Font(const std::filesystem::path& file, int size_px);
  ~Font();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  static constexpr int kMinSize_px = 4;
  static constexpr int kMaxSize_px = 512;

  int size_px() const;
  int ascent_px() const;       // baseline below the top of the line box
  int descent_px() const;      // bottom of the line box below the baseline (positive)
  int line_height_px() const;  // ascent + descent: one line box
  int width_px(const std::string& text) const;

  // The line with its box's top-left at (x, y), coverage times rgba's alpha
  // blended over the image; clipped to the image. Deterministic: the same
  // text and size give the same pixels.
  void draw(Image& image, int x, int y, const std::string& text, const std::uint8_t rgba[4]) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A translucent black box (alpha in [0, 1]) behind text: the rectangle
// [x, x + w) x [y, y + h), clipped to the image.
void shade_box(Image& image, int x, int y, int w, int h, double alpha);

}  // namespace quadsim::render
