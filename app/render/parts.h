// Internal to the renderer: what its parts (primitives, meshes, terrain,
// shadows, overlays) share without GL. Colours are RGBA in [0, 1].
#pragma once

#include "app/render/renderer.h"

namespace quadsim::render {

// A compiled display list (GLuint; gl.h checks the type). 0: none.
using ListId = unsigned int;

// Unit shapes, each one display list (primitives.cc).
struct Primitives {
  ListId cube = 0;      // side 1, centred
  ListId sphere = 0;    // radius 1
  ListId cylinder = 0;  // radius 1, z in [-0.5, 0.5]
  ListId cone = 0;      // base radius 1 at z = 0, apex at z = 1
  ListId disc = 0;      // radius 1 at z = 0, facing +z
  ListId ring = 0;      // the disc without its inner 60 %
};

// Needs a current GL context.
Primitives compile_primitives();

// Towards the sun (light 0); shadows are cast along it.
inline const Vec3 kSunDirection_W = Vec3(0.55, 0.3, 1.0).normalized();
// The sky at the horizon: also the clear colour and the fog's.
inline const Rgba kSkyHorizon(0.86, 0.90, 0.95, 1.0);

}  // namespace quadsim::render
