// Loads a URDF into a RobotDescription (core/robot_description.h). urdfdom stays inside urdf.cc.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>

#include "core/robot_description.h"

namespace quadsim::sim {

// Limits on the input, checked before any parser sees it, so that no file can
// crash or hang the loader (parsers recurse per XML level; reads block on FIFOs).
inline constexpr std::uintmax_t kMaxUrdfBytes = 16u << 20;   // the shipped URDFs are under 20 kB
inline constexpr std::uintmax_t kMaxMeshBytes = 256u << 20;  // the largest shipped mesh is 0.75 MB
inline constexpr int kMaxXmlDepth = 32;                       // a URDF needs 5 (robot/link/visual/geometry/mesh)
inline constexpr std::size_t kMaxUrdfLinks = 1024;            // a quadruped has about 17

// Reads the URDF (a regular file of at most kMaxUrdfBytes, XML nested at most
// kMaxXmlDepth deep, every numeric attribute a finite number) and returns its
// tree, links and joints ordered parents first.
//
// Throws InputError "<file>: <where>: <problem>" naming the link, joint,
// attribute or value for: a missing, unreadable, oversized or non-regular file
// (FIFO, directory, device); XML too deep or malformed; any error or warning
// urdfdom reports; a malformed or non-finite number ("13,715", "abc", "nan",
// "inf"); a tree that is not one tree (a joint cycle, a self-loop, a link with
// two parent joints, two roots, an orphan link, more than kMaxUrdfLinks links);
// an inertial whose mass is not positive or whose inertia tensor is not
// positive-definite or violates the triangle inequality (an ideal thin rod, one
// zero moment and two equal ones, is accepted); a movable joint with a zero
// axis; a limit with lower > upper or a negative effort or velocity; a box or
// cylinder of non-positive size; a sphere of negative radius; a mesh (visual
// or collision) that is missing, not a regular file, larger than
// kMaxMeshBytes, has a zero scale factor, or (COLLADA) nests XML deeper than
// kMaxXmlDepth, or that assimp cannot read as triangles (sim::read_mesh, the
// reader renderer and report use); an unsupported joint type; links whose
// inertia fails a check are named together, in one message.
RobotDescription load_urdf(const std::filesystem::path& path);

}  // namespace quadsim::sim
