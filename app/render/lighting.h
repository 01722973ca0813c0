// Internal to the renderer: the sky behind the scene, and the lights,
// material and fog that everything after it is drawn with.
#pragma once

namespace quadsim::render {

// A vertical gradient over the whole frame, no depth. Resets both matrices.
void draw_sky();

// A sun (light 0, from kSunDirection_W) and a fill light, specular material
// with the colour from glColor, and linear fog into the horizon colour.
// Call with the view matrix loaded: the lights are fixed in the world.
void setup_lighting();

}  // namespace quadsim::render
