// Text through FreeType: glyphs rendered once per character and kept,
// blended into the image by their coverage.
#include "app/render/font.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <array>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <vector>

#include "core/input_error.h"

namespace quadsim::render {
namespace {

constexpr const char* kFontName = "DejaVuSansMono.ttf";
// Debian and Ubuntu first (fonts-dejavu-core), then Fedora, Arch, Alpine.
constexpr std::array<const char*, 4> kFontDirs = {
    "/usr/share/fonts/truetype/dejavu", "/usr/share/fonts/dejavu-sans-mono-fonts", "/usr/share/fonts/TTF",
    "/usr/share/fonts/dejavu"};
constexpr char32_t kReplacement = 0xFFFD;
constexpr int kCoverageMax = 255;  // FreeType's grey levels: 0 (none) to 255 (full)

// FreeType's 26.6 fixed point to whole pixels, rounded outwards.
int ceil_26_6(long v) { return static_cast<int>((v + 63) >> 6); }

// Code points of UTF-8 text; a malformed byte reads as U+FFFD.
std::vector<char32_t> decode_utf8(const std::string& text) {
  std::vector<char32_t> out;
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char b = static_cast<unsigned char>(text[i]);
    const int extra = b < 0x80 ? 0 : (b >> 5) == 0x6 ? 1 : (b >> 4) == 0xE ? 2 : (b >> 3) == 0x1E ? 3 : -1;
    if (extra < 0 || i + extra >= text.size()) {
      out.push_back(kReplacement);
      ++i;
      continue;
    }
    char32_t c = extra == 0 ? b : b & (0x3F >> extra);
    bool ok = true;
    for (int k = 1; k <= extra; ++k) {
      const unsigned char n = static_cast<unsigned char>(text[i + k]);
      ok = ok && (n >> 6) == 0x2;
      c = (c << 6) | (n & 0x3F);
    }
    out.push_back(ok ? c : kReplacement);
    i += ok ? extra + 1 : 1;
  }
  return out;
}

}  // namespace

std::filesystem::path find_font_file() {
  if (const char* env = std::getenv("QUADSIM_FONT"); env != nullptr && *env != '\0') {
    const std::filesystem::path file(env);
    if (!std::filesystem::is_regular_file(file))
      throw InputError("QUADSIM_FONT: '" + file.string() + "': no such font file");
    return file;
  }
  std::string looked;
  for (const char* dir : kFontDirs) {
    const std::filesystem::path file = std::filesystem::path(dir) / kFontName;
    if (std::filesystem::is_regular_file(file)) return file;
    looked += (looked.empty() ? "" : ", ") + std::string(dir);
  }
  throw InputError(std::string("overlay font: ") + kFontName + " not found in " + looked +
                   "; install Debian's fonts-dejavu-core (scripts/setup.sh) or set QUADSIM_FONT to a .ttf file");
}

struct Font::Impl {
  struct Glyph {
    int width = 0, rows = 0;  // bitmap size, px
    int left = 0, top = 0;    // bitmap origin from the pen: right, up
    int advance = 0;          // pen movement, px
    std::vector<std::uint8_t> coverage;  // rows x width, top row first
  };

  FT_Library library = nullptr;
  FT_Face face = nullptr;
  int size_px = 0;
  int ascent = 0, descent = 0;
  mutable std::map<char32_t, Glyph> glyphs;  // rendered on first use

  ~Impl() {
    if (face) FT_Done_Face(face);
    if (library) FT_Done_FreeType(library);
  }

  const Glyph& glyph(char32_t c) const {
    if (auto it = glyphs.find(c); it != glyphs.end()) return it->second;
    Glyph g;
    // Index 0 is the font's missing glyph: drawn for characters it lacks.
    if (FT_Load_Glyph(face, FT_Get_Char_Index(face, c), FT_LOAD_RENDER) == 0) {
      const FT_GlyphSlot slot = face->glyph;
      const FT_Bitmap& bm = slot->bitmap;
      g.width = static_cast<int>(bm.width);
      g.rows = static_cast<int>(bm.rows);
      g.left = slot->bitmap_left;
      g.top = slot->bitmap_top;
      g.advance = static_cast<int>(slot->advance.x >> 6);
      g.coverage.resize(static_cast<std::size_t>(g.width) * g.rows);
      for (int r = 0; r < g.rows; ++r)
        for (int col = 0; col < g.width; ++col)
          g.coverage[static_cast<std::size_t>(r) * g.width + col] = bm.buffer[r * bm.pitch + col];
    }
    return glyphs.emplace(c, std::move(g)).first->second;
  }
};

Font::Font(const std::filesystem::path& file, int size_px) : impl_(std::make_unique<Impl>()) {
  if (size_px < kMinSize_px || size_px > kMaxSize_px)
    throw std::invalid_argument("Font: size_px must be " + std::to_string(kMinSize_px) + " to " +
                                std::to_string(kMaxSize_px) + ", got " + std::to_string(size_px));
  Impl& m = *impl_;
  if (FT_Init_FreeType(&m.library) != 0) throw InputError("FreeType: cannot initialise the library");
  if (const FT_Error e = FT_New_Face(m.library, file.c_str(), 0, &m.face); e != 0)
    throw InputError(file.string() + ": cannot be read as a font (FreeType error " + std::to_string(e) + ")");
  if (FT_Set_Pixel_Sizes(m.face, 0, static_cast<FT_UInt>(size_px)) != 0)
    throw InputError(file.string() + ": no " + std::to_string(size_px) + " px size (not a scalable font?)");
  m.size_px = size_px;
  m.ascent = ceil_26_6(m.face->size->metrics.ascender);
  m.descent = ceil_26_6(-m.face->size->metrics.descender);
}

Font::~Font() = default;

int Font::size_px() const { return impl_->size_px; }
int Font::ascent_px() const { return impl_->ascent; }
int Font::descent_px() const { return impl_->descent; }
int Font::line_height_px() const { return impl_->ascent + impl_->descent; }

int Font::width_px(const std::string& text) const {
  int w = 0;
  for (char32_t c : decode_utf8(text)) w += impl_->glyph(c).advance;
  return w;
}

void Font::draw(Image& image, int x, int y, const std::string& text, const std::uint8_t rgba[4]) const {
  const int baseline = y + impl_->ascent;
  int pen = x;
  for (char32_t c : decode_utf8(text)) {
    const Impl::Glyph& g = impl_->glyph(c);
    for (int r = 0; r < g.rows; ++r) {
      const int py = baseline - g.top + r;
      if (py < 0 || py >= image.height) continue;
      for (int col = 0; col < g.width; ++col) {
        const int px = pen + g.left + col;
        const int cover = g.coverage[static_cast<std::size_t>(r) * g.width + col];
        if (px < 0 || px >= image.width || cover == 0) continue;
        // Integer blending keeps the result exact and the same on every machine.
        const int a = cover * rgba[3];  // of kCoverageMax * 255
        constexpr int kFull = kCoverageMax * 255;
        std::uint8_t* p = image.pixel(px, py);
        for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>((p[k] * (kFull - a) + rgba[k] * a + kFull / 2) / kFull);
      }
    }
    pen += g.advance;
  }
}

void shade_box(Image& image, int x, int y, int w, int h, double alpha) {
  for (int py = std::max(0, y); py < std::min(image.height, y + h); ++py)
    for (int px = std::max(0, x); px < std::min(image.width, x + w); ++px) {
      std::uint8_t* p = image.pixel(px, py);
      for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>(p[k] * (1.0 - alpha) + 0.5);
    }
}

}  // namespace quadsim::render
