// Internal to the renderer: the overlays of a frame. Markers, arrows and paths
// are drawn into the GL frame; text is drawn into the finished image.
#pragma once

#include "app/render/font.h"
#include "app/render/parts.h"

namespace quadsim::render {

// Markers on the ground (depth tested, pulled towards the camera against
// z-fighting), then arrows and paths over everything. Clears the depth buffer.
void draw_overlay_shapes(const Overlay& overlay, const Primitives& primitives);

// The text lines top left, over a translucent box.
void draw_overlay_text(Image& image, const Overlay& overlay, const Font& font);

// The overlay's em size for an image height when SceneOptions::text_size_px is 0.
int default_text_size_px(int image_height_px);

}  // namespace quadsim::render
