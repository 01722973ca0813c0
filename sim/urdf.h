// Loads a URDF into a RobotDescription (core/robot_description.h). urdfdom stays inside urdf.cc.
#pragma once

#include <filesystem>

#include "core/robot_description.h"

namespace quadsim::sim {

// Throws InputError naming the file and element for a missing or malformed
// file, a broken joint tree, unsupported joint types or bad inertials.
RobotDescription load_urdf(const std::filesystem::path& path);

}  // namespace quadsim::sim
