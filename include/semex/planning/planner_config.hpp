#pragma once
// Settings of the receding-horizon next-best-view planner (after nbvplanner),
// read from config/planner.yaml. Gains are measured in "unknown-voxel units": every gain
// is divided by its value for one never-observed voxel, so the thresholds mean the same
// for every gain (bircher counts unknown voxels; the others weigh uncertainty).

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

namespace semex {

class ConfigReader;

enum class GainKind {
  kBircher,           // 1 per unknown voxel (Bircher et al. 2016)
  kOccupancy,         // occupancy entropy H_o
  kSemantic,          // H_o * sum_k w_k H_s,k (the paper)
  kSemanticFrontier,  // ours: unknown voxels weighted by the class of the mapped surface they
                      // continue; known voxels only by the entropy a view can still remove
};

[[nodiscard]] std::string_view to_string(GainKind kind);

enum class YawMode {
  kRandom,      // nbvplanner: each node gets a uniformly random yaw
  kBestSector,  // each node looks where its view gain is highest (of yaw_sectors)
  // Random yaws in the tree, and the pose flown next turned to its best sector: the heading
  // flown is chosen as under best_sector, for one sector search a plan instead of one a node.
  kBestNext,
};

[[nodiscard]] std::string_view to_string(YawMode mode);

// Global re-positioning: when the local tree finds no view worth flying to, fly to the
// best viewpoint of the frontier anywhere in the mapped free space (GlobalPlanner).
struct GlobalPlannerConfig {
  bool enabled = true;
  double cluster_size = 2.4;  // m, frontier cells are grouped in cubes of this edge
  // Candidate viewpoints of a cluster: at these horizontal distances (m) from its centroid,
  // at `azimuths` evenly spread bearings, at the centroid's height plus each offset (m,
  // clamped to the bounds), looking at the centroid.
  std::vector<double> standoffs{2.5, 4.0};
  int azimuths = 8;
  std::vector<double> height_offsets{0.0, -1.5, 1.5};
  // Clusters whose viewpoints are scored at a time, most promising first.
  int clusters_per_round = 8;
  // Utility of a viewpoint: view gain * exp(-distance_lambda * flight distance).
  double distance_lambda = 0.05;
  // A viewpoint reached or abandoned this many times (and the ones within a metre of it)
  // is set aside.
  int max_failures = 2;
  // Every this many local steps the global plan is made as well, and flown instead when its
  // goal's utility beats the best of the local tree (each node's view gain times
  // exp(-distance_lambda * its path length)): the local tree, which never runs out of some
  // unknown space nearby, does not keep the vehicle from the frontier that matters more
  // elsewhere. 0: global plans only when the local tree finds nothing.
  int compare_every = 0;
};

struct PlannerConfig {
  GainKind gain = GainKind::kSemanticFrontier;
  // One weight per class (classes.yaml order), non-negative, summing to 1.
  std::vector<double> class_weights{0.1, 0.1, 0.6, 0.1, 0.1};
  // Where the vehicle's centre may go (m, world frame). Its box must stay on the mapped
  // grid (the workspace), so leave a margin of the box's size to the workspace's faces.
  Eigen::Vector3d bounds_min{0.0, 0.0, 1.0};
  Eigen::Vector3d bounds_max{145.0, 30.0, 7.5};
  // RRT growth (nbvplanner's names in brackets).
  double extension_range = 1.5;  // m, longest edge [extensionRange]
  int initial_nodes = 30;        // nodes grown before the best branch may be taken [initIter]
  int max_nodes = 300;  // cutoff: nodes grown at most while no node has gain [cuttoffIterations]
  // Samples are drawn within this radius (m) of the root, inside the bounds; 0 draws from
  // the whole bounds as nbvplanner does (a strong pull along the dock's long axis).
  double sample_radius = 0.0;
  // View gain: voxels within gain_range (m) of the camera, inside its frustum, and not
  // behind an occupied voxel.
  double gain_range = 6.0;
  double degressive_lambda = 0.5;  // node gain weight exp(-lambda * path length)
  // Exploration is done when no node reaches this view gain (unknown-voxel units).
  double gain_threshold = 5.0;
  // Collision checks treat unknown voxels as obstacles (the safe default).
  bool unknown_is_obstacle = true;
  // m of clearance kept around the vehicle's box (semex/core/collision_box.hpp) by every
  // collision check, and by the poses the observable ground truth may use.
  double safety_margin = 0.0;
  YawMode yaw_mode = YawMode::kRandom;
  int yaw_sectors = 16;  // kBestSector: candidate yaws, evenly spread
  // Start of the mission: turn on the spot by this much (degrees), in steps of at most
  // 90 degrees, mapping the surroundings before the first plan (the space around a drone
  // that has just taken off is unknown, and unknown space is not flown through).
  double initial_turn_deg = 360.0;
  // Stuck (no collision-free extension at all): fly back this far (m) along the flown
  // path and try again; after max_stuck consecutive attempts the mission ends "stuck".
  double backoff_distance = 2.0;
  int max_stuck = 5;
  // kSemanticFrontier: an unknown voxel continues the mapped surfaces within this many
  // voxels (a cube of 2r+1 per side).
  int surface_radius = 2;
  GlobalPlannerConfig global;
  // The mission: where the vehicle starts (body position, m; yaw about W z, degrees) and
  // how many planning iterations it flies at most (`semex run --iterations` overrides).
  Eigen::Vector3d start_position{13.0, 3.0, 3.0};
  double start_yaw_deg = 30.0;
  int iterations = 300;

  void validate() const;  // throws InvalidField
  // Reads the `planner` map; num_classes checks the weight count. Keys left out take the
  // struct's defaults, except: class_weights (uniform over num_classes), bounds
  // (`default_bounds_*`, the workspace the caller maps) and start (`default_start_*`).
  struct Defaults {
    Eigen::Vector3d bounds_min{0.0, 0.0, 1.0};
    Eigen::Vector3d bounds_max{145.0, 30.0, 7.5};
    Eigen::Vector3d start_position{13.0, 3.0, 3.0};
    double start_yaw_deg = 30.0;
  };
  [[nodiscard]] static PlannerConfig from_config(const ConfigReader& root, int num_classes,
                                                 const Defaults& defaults);
};

}  // namespace semex
