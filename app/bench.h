// `quadsim bench <what>`: benchmark programs that print JSON figures.
#pragma once

#include <nlohmann/json.hpp>

namespace quadsim::app {

// Standing robot, one entry per URDF (the project's; PyBullet's when
// ../shared is present), each with all collision shapes and with feet only.
nlohmann::json bench_physics(int steps);

}  // namespace quadsim::app
