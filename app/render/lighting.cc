// Sky, lights, material and fog.
#include "app/render/lighting.h"

#include "app/render/gl.h"
#include "app/render/parts.h"

namespace quadsim::render {
namespace {

constexpr double kFogStart_m = 8.0;
constexpr double kFogEnd_m = 22.0;
constexpr float kShininess = 40.0f;  // specular exponent
const Rgba kSkyTop(0.50, 0.66, 0.86, 1.0);

void setup_lights() {
  const Vec3& L = kSunDirection_W;
  const float sun[4] = {float(L.x()), float(L.y()), float(L.z()), 0.0f};
  const float fill_dir[4] = {-0.2f, -0.8f, 0.3f, 0.0f};
  const float sun_diffuse[4] = {0.78f, 0.76f, 0.72f, 1.0f};
  const float sun_specular[4] = {0.35f, 0.35f, 0.35f, 1.0f};
  const float fill_diffuse[4] = {0.30f, 0.31f, 0.34f, 1.0f};
  const float none[4] = {0, 0, 0, 1};
  const float ambient[4] = {0.30f, 0.30f, 0.32f, 1.0f};
  glLightfv(GL_LIGHT0, GL_POSITION, sun);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, sun_diffuse);
  glLightfv(GL_LIGHT0, GL_SPECULAR, sun_specular);
  glLightfv(GL_LIGHT1, GL_POSITION, fill_dir);
  glLightfv(GL_LIGHT1, GL_DIFFUSE, fill_diffuse);
  glLightfv(GL_LIGHT1, GL_SPECULAR, none);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  glEnable(GL_LIGHT0);
  glEnable(GL_LIGHT1);
}

}  // namespace

void draw_sky() {
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_LIGHTING);
  glDisable(GL_FOG);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glBegin(GL_QUADS);
  gl::color(kSkyHorizon);
  glVertex2d(-1, -1);
  glVertex2d(1, -1);
  gl::color(kSkyTop);
  glVertex2d(1, 1);
  glVertex2d(-1, 1);
  glEnd();
  glEnable(GL_DEPTH_TEST);
}

void setup_lighting() {
  setup_lights();
  glEnable(GL_LIGHTING);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  const float specular[4] = {0.3f, 0.3f, 0.3f, 1.0f};
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, specular);
  glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, kShininess);
  const float fog_colour[4] = {float(kSkyHorizon[0]), float(kSkyHorizon[1]), float(kSkyHorizon[2]), 1.0f};
  glFogi(GL_FOG_MODE, GL_LINEAR);
  glFogfv(GL_FOG_COLOR, fog_colour);
  glFogf(GL_FOG_START, kFogStart_m);
  glFogf(GL_FOG_END, kFogEnd_m);
  glEnable(GL_FOG);
}

}  // namespace quadsim::render
