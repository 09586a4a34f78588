#include "pipeline/app/run_report.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "pipeline/app/output_set.hpp"
#include "pipeline/app/stop_signal.hpp"
#include "semex/core/atomic_file.hpp"
#include "semex/core/class_colours.hpp"
#include "semex/core/errors.hpp"
#include "semex/core/json_number.hpp"
#include "semex/core/number_text.hpp"
#include "semex/core/sample_statistics.hpp"
#include "semex/io/image_file.hpp"
#include "semex/io/line_plot.hpp"
#include "semex/io/tum_index_file.hpp"
#include "semex/mapping/map_export.hpp"
#include "semex/mapping/map_picture.hpp"
#include "semex/sim/body_collision.hpp"

namespace semex::app {
namespace {

namespace fs = std::filesystem;

// The overview and the top view of the map, the flown trajectory drawn on the top view.
cv::Mat map_picture(const MissionOutcome& mission) {
  const MissionConfig& c = mission.config;
  const ClassColours colours = class_colours(c.classes);
  const Eigen::AlignedBox3f ws(c.scene.workspace.min, c.scene.workspace.max);
  const cv::Mat overview = render_perspective(mission.map, colours, overview_camera(ws));
  TopView top_view;
  top_view.width = overview.cols;
  cv::Mat top = render_top_view(mission.map, colours, ws, top_view);
  const double m = (ws.max().x() - ws.min().x()) / top_view.width;
  auto pixel = [&](const Eigen::Vector3d& p) {
    return cv::Point(static_cast<int>((p.x() - ws.min().x()) / m),
                     static_cast<int>((ws.max().y() - p.y()) / m));
  };
  const auto& traj = mission.trajectory;
  for (std::size_t i = 1; i < traj.size(); ++i) {
    cv::line(top, pixel(traj[i - 1].T_W_B.translation()), pixel(traj[i].T_W_B.translation()),
             cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  if (!traj.empty()) {
    cv::circle(top, pixel(traj.front().T_W_B.translation()), 4, cv::Scalar(0, 160, 0), -1);
    cv::circle(top, pixel(traj.back().T_W_B.translation()), 4, cv::Scalar(0, 0, 200), -1);
  }
  cv::Mat out;
  cv::vconcat(overview, top, out);
  return out;
}

std::vector<double> column(const std::vector<IterationRecord>& records,
                           double (*get)(const IterationRecord&)) {
  std::vector<double> v;
  v.reserve(records.size());
  for (const IterationRecord& r : records) v.push_back(get(r));
  return v;
}

}  // namespace

std::string metrics_csv_header(const ClassSet& classes) {
  std::string h =
      "iteration,sim_time_s,path_length_m,entropy_total,occupancy_entropy,semantic_entropy,"
      "view_gain,best_gain,nodes,occupied_total";
  for (const SemanticClass& c : classes.all()) h += ",occupied_" + c.name;
  h += ",coverage_total";
  for (const SemanticClass& c : classes.all()) h += ",coverage_" + c.name;
  h += ",planning_ms,mapping_ms,frames,action,render_ms";
  h += ",coverage_observable_total";
  for (const SemanticClass& c : classes.all()) h += ",coverage_observable_" + c.name;
  return h;
}

std::string metrics_csv_row(const IterationRecord& r) {
  std::ostringstream s;
  s << r.iteration << ',' << format_double(r.sim_time_s) << ',' << format_double(r.path_length_m)
    << ',' << format_double(r.entropy_total()) << ',' << format_double(r.occupancy_entropy) << ','
    << format_double(r.semantic_entropy) << ',' << format_double(r.view_gain) << ','
    << format_double(r.best_gain) << ',' << r.nodes << ',' << r.occupied_total;
  for (std::uint64_t n : r.occupied_per_class) s << ',' << n;
  s << ',' << format_double(r.coverage_total);
  for (double c : r.coverage_per_class) s << ',' << format_double(c);
  s << ',' << format_double(r.planning_ms) << ',' << format_double(r.mapping_ms) << ',' << r.frames
    << ',' << r.action << ',' << format_double(r.render_ms);
  s << ',' << format_double(r.coverage_observable_total);
  for (double c : r.coverage_observable_per_class) s << ',' << format_double(c);
  return s.str();
}

MissionOutcome outcome_of(const ExplorationMission& mission) {
  return {mission.config(),       mission.map(),      mission.trajectory(),  mission.termination(),
          mission.frames_fused(), mission.rejected(), mission.stuck_events()};
}

namespace {

// coverage.png and entropy.png.
void write_plots(const MissionOutcome& mission, const std::vector<IterationRecord>& records,
                 const ClassColours& colours, const fs::path& out) {
  const MissionConfig& c = mission.config;
  const ClassSet& classes = c.classes;
  const std::vector<double> it =
      column(records, [](const IterationRecord& r) { return static_cast<double>(r.iteration); });
  std::vector<PlotSeries> coverage;
  for (const SemanticClass& k : classes.all()) {
    if (k.name == "sky") continue;  // the sky has no surface
    PlotSeries s;
    s.label = k.name;
    s.x = it;
    for (const IterationRecord& r : records) {
      s.y.push_back(r.coverage_per_class.at(static_cast<std::size_t>(k.id)));
    }
    s.colour = colour_of(colours, k.id);
    coverage.push_back(std::move(s));
  }
  coverage.push_back({"total",
                      it,
                      column(records, [](const IterationRecord& r) { return r.coverage_total; }),
                      {},
                      {},
                      RgbColour{0, 0, 0}});
  coverage.push_back(
      {"total, observable",
       it,
       column(records, [](const IterationRecord& r) { return r.coverage_observable_total; }),
       {},
       {},
       RgbColour{128, 128, 128}});
  PlotOptions cov_opt;
  cov_opt.title = "Ground-truth surface coverage (" + std::string(to_string(c.planner.gain)) + ")";
  cov_opt.x_label = "iteration";
  cov_opt.y_label = "fraction of surface voxels mapped occupied";
  cov_opt.y_min = 0.0;
  write_line_plot(out / "coverage.png", coverage, cov_opt);
  PlotOptions ent_opt;
  ent_opt.title = "Map entropy (occupancy + semantic, workspace)";
  ent_opt.x_label = "iteration";
  ent_opt.y_label = "nats";
  write_line_plot(out / "entropy.png",
                  {{"total",
                    it,
                    column(records, [](const IterationRecord& r) { return r.entropy_total(); }),
                    {},
                    {},
                    plot_palette(0)},
                   {"occupancy",
                    it,
                    column(records, [](const IterationRecord& r) { return r.occupancy_entropy; }),
                    {},
                    {},
                    plot_palette(1)},
                   {"semantic",
                    it,
                    column(records, [](const IterationRecord& r) { return r.semantic_entropy; }),
                    {},
                    {},
                    plot_palette(2)}},
                  ent_opt);
}

// Whether the body flew into the scene (BodyCollisionChecker): poses checked, poses in
// collision and the first of them (null without one). Logs a warning when it did.
nlohmann::json collisions_json(const MissionOutcome& mission) {
  const MissionConfig& c = mission.config;
  nlohmann::json j{{"poses_checked", 0}, {"colliding_poses", 0}, {"first", nullptr}};
  if (!c.scene.built()) return j;
  const CollisionReport r =
      BodyCollisionChecker(c.scene, c.vehicle.body_half_extents).check(mission.trajectory);
  j["poses_checked"] = r.poses;
  j["colliding_poses"] = r.colliding_poses;
  if (r.first) {
    const Eigen::Vector3d p = r.first->T_W_B.translation();
    j["first"] = {{"stamp", r.first->stamp}, {"position", {p.x(), p.y(), p.z()}}};
    spdlog::warn(
        "the vehicle's body was inside the scene at {} of {} poses, first at t = {:.1f} s, "
        "({:.2f}, {:.2f}, {:.2f}): the map let the planner fly through a solid",
        r.colliding_poses, r.poses, r.first->stamp, p.x(), p.y(), p.z());
  }
  return j;
}

void write_summary(const MissionOutcome& mission, const std::vector<IterationRecord>& records,
                   const RunInfo& info, const std::vector<std::string>& outputs_failed,
                   const fs::path& out) {
  const MissionConfig& c = mission.config;
  const ClassSet& classes = c.classes;
  const IterationRecord& last = records.back();
  nlohmann::json s;
  s["iterations"] = last.iteration;
  s["termination"] = to_string(mission.termination);
  s["mode"] = info.mode;
  nlohmann::json cov = nlohmann::json::object();
  nlohmann::json occ = nlohmann::json::object();
  for (const SemanticClass& k : classes.all()) {
    cov[k.name] =
        number_or_null<nlohmann::json>(last.coverage_per_class.at(static_cast<std::size_t>(k.id)));
    occ[k.name] = last.occupied_per_class.at(static_cast<std::size_t>(k.id));
  }
  s["coverage"] = cov;
  s["coverage_total"] = number_or_null<nlohmann::json>(last.coverage_total);
  // Against the voxels some allowed pose sees: null for a class with no observable voxel.
  nlohmann::json cov_observable = nlohmann::json::object();
  for (const SemanticClass& k : classes.all()) {
    const auto i = static_cast<std::size_t>(k.id);
    cov_observable[k.name] = number_or_null<nlohmann::json>(
        i < last.coverage_observable_per_class.size() ? last.coverage_observable_per_class[i]
                                                      : std::nan(""));
  }
  s["coverage_observable"] = cov_observable;
  s["coverage_observable_total"] = number_or_null<nlohmann::json>(last.coverage_observable_total);
  s["occupied"] = occ;
  s["occupied_total"] = last.occupied_total;
  s["entropy_final"] = last.entropy_total();
  s["path_length_m"] = last.path_length_m;
  s["sim_time_s"] = last.sim_time_s;
  std::vector<double> planning;
  std::vector<double> mapping;
  std::vector<double> mapping_per_frame;
  for (const IterationRecord& r : records) {
    if (r.iteration == 0) continue;
    if (r.nodes > 0) planning.push_back(r.planning_ms);
    if (r.frames > 0) {
      mapping.push_back(r.mapping_ms);
      mapping_per_frame.push_back(r.mapping_ms / static_cast<double>(r.frames));
    }
  }
  s["planning_ms_median"] = number_or_null<nlohmann::json>(median_of(planning));
  s["mapping_ms_median"] = number_or_null<nlohmann::json>(median_of(mapping));
  s["mapping_ms_per_frame_median"] = number_or_null<nlohmann::json>(median_of(mapping_per_frame));
  s["frames_fused"] = mission.frames_fused;
  s["rejected"] = mission.rejected;
  s["stuck_events"] = mission.stuck_events;
  s["collisions"] = collisions_json(mission);
  s["seed"] = info.seed;
  s["gain"] = to_string(c.planner.gain);
  s["segmentation"] = c.segmentation.backend;
  s["class_weights"] = c.planner.class_weights;
  s["yaw_mode"] = to_string(c.planner.yaw_mode);
  s["wall_s"] = info.wall_s;
  if (!info.pipeline.empty()) s["pipeline"] = info.pipeline;
  s["outputs_failed"] = outputs_failed;  // "name: reason"; a run with any is not complete
  write_file_atomically(out / "summary.json", s.dump(2) + "\n");
}

}  // namespace

void write_run_outputs(const MissionOutcome& mission, const std::vector<IterationRecord>& records,
                       const RunInfo& info, const fs::path& out) {
  create_output_directory(out);
  const ClassColours colours = class_colours(mission.config.classes);
  // summary.json says a run is complete (`semex experiment` resumes by it): a stale one
  // must not outlive a rewrite that fails.
  std::error_code ec;
  fs::remove(out / "summary.json", ec);
  // The map first (what a flight exists for; a second signal waits for its rename), the
  // summary last, listing what could not be written; an output that fails costs none of the
  // others, and all failures are reported at the end.
  OutputSet outputs(out);
  outputs.write("map.ot", [&] {
    const StopSignal::ExitDeferral whole_map;
    mission.map.save(out / "map.ot");
  });
  outputs.write("metrics.csv", [&] {
    std::string csv = metrics_csv_header(mission.config.classes) + "\n";
    for (const IterationRecord& r : records) csv += metrics_csv_row(r) + "\n";
    write_file_atomically(out / "metrics.csv", csv);
  });
  outputs.write("trajectory.txt", [&] {
    std::string traj =
        "# semex run: vehicle body pose T_W_B at every camera frame\n"
        "# timestamp tx ty tz qx qy qz qw\n";
    for (const StampedPose& p : mission.trajectory) {
      traj += format_pose_line(p.stamp, p.T_W_B) + "\n";
    }
    write_file_atomically(out / "trajectory.txt", traj);
  });
  outputs.write("map_color.ot",
                [&] { export_color_octree(mission.map, colours, out / "map_color.ot"); });
  outputs.write("map.ply", [&] { export_ply(mission.map, colours, out / "map.ply"); });
  outputs.write("map.png", [&] { write_png_atomically(out / "map.png", map_picture(mission)); });
  outputs.write("coverage.png, entropy.png", [&] { write_plots(mission, records, colours, out); });
  const std::vector<std::string> failed = outputs.failures();
  outputs.write("summary.json", [&] { write_summary(mission, records, info, failed, out); });
  outputs.finish();
}

}  // namespace semex::app
