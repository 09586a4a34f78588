#include "semex/mapping/map_export.hpp"

#include <array>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>

#include "semex/core/atomic_file.hpp"
#include "semex/core/errors.hpp"
#include "semex/mapping/map_queries.hpp"

namespace semex {
namespace {

// Builds the node structure directly: OctoMap's public API only creates nodes at depth 16
// (setNodeValue / updateNode), so a pruned leaf would have to be expanded into up to 8^16
// voxels. The tree's root is protected, hence the subclass; it adds no data or behaviour,
// so the object is an ordinary ColorOcTree to everyone else (type name, I/O, deletion).
class ColorOcTreeCopy final : public octomap::ColorOcTree {
 public:
  explicit ColorOcTreeCopy(double resolution) : ColorOcTree(resolution) {}

  void copy_structure(const SemanticOcTree& src, const ClassColours& colours) {
    if (src.getRoot() == nullptr) return;
    root = new octomap::ColorOcTreeNode();  // owned by the tree, as OctoMap's own nodes
    tree_size = 1;
    size_changed = true;
    copy_node(src, *src.getRoot(), *root, colours);
  }

 private:
  void copy_node(const SemanticOcTree& src, const SemanticOcTreeNode& from,
                 octomap::ColorOcTreeNode& to, const ClassColours& colours) {
    to.setLogOdds(from.getLogOdds());
    const RgbColour c = colour_of(colours, from.most_likely(src.num_classes()));
    to.setColor(c.r, c.g, c.b);
    for (unsigned i = 0; i < 8; ++i) {
      if (src.nodeChildExists(&from, i)) {
        copy_node(src, *src.getNodeChild(&from, i), *createNodeChild(&to, i), colours);
      }
    }
  }
};

// -- PLY ------------------------------------------------------------------------------------

struct PlyVertex {
  float x, y, z;
  RgbColour colour;
  std::uint8_t class_id;
  float confidence, occupancy, size;
};

void put_le32(std::string& out, std::uint32_t v) {
  const char bytes[4] = {static_cast<char>(v & 0xFFu), static_cast<char>((v >> 8) & 0xFFu),
                         static_cast<char>((v >> 16) & 0xFFu), static_cast<char>(v >> 24)};
  out.append(bytes, 4);
}

void put_float_le(std::string& out, float v) { put_le32(out, std::bit_cast<std::uint32_t>(v)); }

void put_float_text(std::string& out, float v) {
  std::array<char, 32> buf{};
  const auto [ptr, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  out.append(buf.data(), ec == std::errc() ? ptr : buf.data());
}

std::string ply_header(std::size_t count, PlyFormat format) {
  std::string h = "ply\n";
  h += format == PlyFormat::kAscii ? "format ascii 1.0\n" : "format binary_little_endian 1.0\n";
  h += "comment semex semantic octree voxel centres\n";
  h += "element vertex " + std::to_string(count) + "\n";
  h += "property float x\n"
       "property float y\n"
       "property float z\n"
       "property uchar red\n"
       "property uchar green\n"
       "property uchar blue\n"
       "property uchar class_id\n"
       "property float confidence\n"
       "property float occupancy\n"
       "property float size\n"
       "end_header\n";
  return h;
}

}  // namespace

std::unique_ptr<octomap::ColorOcTree> to_color_octree(const SemanticOcTree& tree,
                                                      const ClassColours& colours) {
  auto out = std::make_unique<ColorOcTreeCopy>(tree.getResolution());
  out->setOccupancyThres(tree.getOccupancyThres());
  out->setProbHit(tree.getProbHit());
  out->setProbMiss(tree.getProbMiss());
  out->setClampingThresMin(tree.getClampingThresMin());
  out->setClampingThresMax(tree.getClampingThresMax());
  out->copy_structure(tree, colours);
  return out;
}

void export_color_octree(const SemanticOcTree& tree, const ClassColours& colours,
                         const std::filesystem::path& file) {
  const auto colour_tree = to_color_octree(tree, colours);
  std::ostringstream out(std::ios::binary);
  if (!colour_tree->write(out)) throw IoError(file, "cannot serialise the colour octree");
  write_file_atomically(file, out.view());
}

void export_ply(const SemanticOcTree& tree, const ClassColours& colours,
                const std::filesystem::path& file, bool occupied_only, PlyFormat format) {
  const int num_classes = tree.num_classes();
  std::vector<PlyVertex> vertices;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const SemanticOcTreeNode& node = *it;
    if (occupied_only && !tree.isNodeOccupied(node)) continue;
    const int cls = node.most_likely(num_classes);
    const octomap::point3d c = it.getCoordinate();
    vertices.push_back({c.x(), c.y(), c.z(), colour_of(colours, cls),
                        static_cast<std::uint8_t>(cls), node.probabilities(num_classes)[cls],
                        static_cast<float>(node.getOccupancy()), static_cast<float>(it.getSize())});
  }

  std::string bytes = ply_header(vertices.size(), format);
  if (format == PlyFormat::kBinaryLittleEndian) {
    bytes.reserve(bytes.size() + vertices.size() * 28);
    for (const PlyVertex& v : vertices) {
      put_float_le(bytes, v.x);
      put_float_le(bytes, v.y);
      put_float_le(bytes, v.z);
      const char rgbc[4] = {static_cast<char>(v.colour.r), static_cast<char>(v.colour.g),
                            static_cast<char>(v.colour.b), static_cast<char>(v.class_id)};
      bytes.append(rgbc, 4);
      put_float_le(bytes, v.confidence);
      put_float_le(bytes, v.occupancy);
      put_float_le(bytes, v.size);
    }
  } else {
    for (const PlyVertex& v : vertices) {
      for (float f : {v.x, v.y, v.z}) {
        put_float_text(bytes, f);
        bytes += ' ';
      }
      for (int u : {v.colour.r, v.colour.g, v.colour.b, v.class_id}) {
        bytes += std::to_string(u);
        bytes += ' ';
      }
      put_float_text(bytes, v.confidence);
      bytes += ' ';
      put_float_text(bytes, v.occupancy);
      bytes += ' ';
      put_float_text(bytes, v.size);
      bytes += '\n';
    }
  }
  write_file_atomically(file, bytes);
}

}  // namespace semex
