// The robot's visuals as draw calls, and drawing them in given link poses.
#include "app/render/robot_parts.h"

#include <algorithm>
#include <map>

#include "app/render/gl.h"
#include "app/render/meshes.h"

namespace quadsim::render {

std::vector<Part> build_parts(const RobotDescription& robot, const Primitives& primitives) {
  std::vector<Part> parts;
  std::map<std::filesystem::path, std::vector<MeshList>> meshes;  // each file read once
  for (int l = 0; l < static_cast<int>(robot.links.size()); ++l) {
    for (const Shape& s : robot.links[l].visuals) {
      Part p;
      p.link = l;
      p.T_LS = s.T_LS;
      p.rgba = s.rgba;
      switch (s.type) {
        case Shape::Type::kBox:
          p.list = primitives.cube;
          p.scale = s.box_size;
          break;
        case Shape::Type::kCylinder:
          p.list = primitives.cylinder;
          p.scale = Vec3(s.radius, s.radius, s.length);
          break;
        case Shape::Type::kSphere:
          p.list = primitives.sphere;
          p.scale = Vec3::Constant(s.radius);
          break;
        case Shape::Type::kMesh: {
          auto it = meshes.find(s.mesh);
          if (it == meshes.end()) it = meshes.emplace(s.mesh, compile_mesh(s.mesh)).first;
          p.scale = s.mesh_scale;
          for (const MeshList& mesh : it->second) {
            Part q = p;
            q.list = mesh.list;
            q.rgba = Rgba(s.rgba[0] * mesh.rgba[0], s.rgba[1] * mesh.rgba[1], s.rgba[2] * mesh.rgba[2], s.rgba[3]);
            parts.push_back(q);
          }
          continue;
        }
      }
      parts.push_back(p);
    }
  }
  return parts;
}

int links_needed(const std::vector<Part>& parts) {
  int n = 0;
  for (const Part& p : parts) n = std::max(n, p.link + 1);
  return n;
}

void draw_parts(const std::vector<Part>& parts, const std::vector<Eigen::Isometry3d>& T_WL, bool with_colour) {
  for (const Part& p : parts) {
    glPushMatrix();
    gl::mult(T_WL[p.link] * p.T_LS);
    glScaled(p.scale.x(), p.scale.y(), p.scale.z());
    if (with_colour) gl::color(p.rgba);
    glCallList(p.list);
    glPopMatrix();
  }
}

}  // namespace quadsim::render
