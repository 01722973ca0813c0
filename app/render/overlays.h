// Internal to the renderer: the overlays of a frame. Markers, arrows and paths
// are drawn into the GL frame; text is drawn into the finished image.
#pragma once

#include "app/render/parts.h"

namespace quadsim::render {

// Markers on the ground (depth tested, pulled towards the camera against
// z-fighting), then arrows and paths over everything. Clears the depth buffer.
void draw_overlay_shapes(const Overlay& overlay, const Primitives& primitives);

// The text lines top left; text_scale 0: from the image height.
void draw_overlay_text(Image& image, const Overlay& overlay, int text_scale);

}  // namespace quadsim::render
