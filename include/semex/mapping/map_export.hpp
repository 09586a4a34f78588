#pragma once
// The semantic map in formats other tools open: an OctoMap ColorOcTree (.ot, for octovis and
// ROS's octomap tools) and a PLY point cloud of voxel centres (MeshLab, CloudCompare, Open3D).
// Both are written through a temporary file renamed into place, so a viewer never sees half
// a file. Like the queries, exports read the tree only: run them under the map's shared lock.

#include <octomap/ColorOcTree.h>

#include <filesystem>
#include <memory>

#include "semex/core/class_colours.hpp"
#include "semex/mapping/semantic_octree.hpp"

namespace semex {

// A ColorOcTree with the tree's resolution, occupancy thresholds and clamping, and exactly
// its node structure: every node (inner, pruned leaf, voxel) keeps its log-odds bit for bit
// and is coloured by its own most likely class (an inner node's class is that of its most
// occupied child, see SemanticOcTreeNode::updateOccupancyChildren).
[[nodiscard]] std::unique_ptr<octomap::ColorOcTree> to_color_octree(const SemanticOcTree& tree,
                                                                    const ClassColours& colours);

// Writes to_color_octree(tree, colours) as a binary .ot (AbstractOcTree::write), readable by
// AbstractOcTree::read as a "ColorOcTree". The .ot format stores resolution and nodes only,
// not the occupancy threshold: a reader (octovis) applies its own, OctoMap's default 0.5,
// so it may show as occupied voxels that this map's threshold calls free. Throws IoError
// naming `file` when it cannot be written (missing directory, no permission, disk full).
void export_color_octree(const SemanticOcTree& tree, const ClassColours& colours,
                         const std::filesystem::path& file);

enum class PlyFormat { kBinaryLittleEndian, kAscii };

// Writes one vertex per leaf of the tree, at the leaf centre (a pruned leaf once, with its
// edge length in `size`), in OctoMap's leaf order, with the properties
//   float x, y, z          centre, metres (world frame)
//   uchar red, green, blue class colour of the most likely class
//   uchar class_id         the most likely class
//   float confidence       its probability (1/K for a never-observed voxel)
//   float occupancy        occupancy probability
//   float size             edge length, metres
// occupied_only: only leaves above the occupancy threshold (the usual "what is there"
// cloud); otherwise free leaves too (tell them apart by `occupancy`). Binary is the default
// because it is exact and ~3x smaller; ASCII prints each float as the shortest text that
// reads back as the same float (locale-independent). Throws IoError naming `file` when it
// cannot be written.
void export_ply(const SemanticOcTree& tree, const ClassColours& colours,
                const std::filesystem::path& file, bool occupied_only = true,
                PlyFormat format = PlyFormat::kBinaryLittleEndian);

}  // namespace semex
