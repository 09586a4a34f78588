// What a drone integrator writes to map a recorded RGB-D sequence with semex: the installed
// configuration is loaded, a short TUM-layout sequence is recorded with the simulator (a real
// system records its camera instead), and the open-loop runtime (capture, segmentation,
// projection and fusion stage threads) maps it; the map is saved as an OctoMap .ot file.
//
//   map_sequence [--config FILE] [--frames N] [--out DIR]
//
// Prints one line: frames captured and fused, leaf voxels of the map, and the map's file.

#include <cmath>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <string_view>

#include "pipeline/app_config.hpp"
#include "pipeline/frame_source.hpp"
#include "pipeline/staged_pipeline.hpp"
#include "semex/io/tum_sequence_writer.hpp"
#include "semex/sim/depth_noise.hpp"
#include "semex/sim/renderer.hpp"

namespace fs = std::filesystem;

namespace {

// Along the hull's south side of the default shipyard, turning slowly towards it.
Eigen::Isometry3d pose(int i) {
  Eigen::Isometry3d T_W_B = Eigen::Isometry3d::Identity();
  T_W_B.translation() = Eigen::Vector3d(30.0, 4.0 + 0.2 * i, 3.0);
  T_W_B.linear() = Eigen::AngleAxisd((90.0 + 3.0 * i) * M_PI / 180.0, Eigen::Vector3d::UnitZ())
                       .toRotationMatrix();
  return T_W_B;
}

void record(const semex::app::AppConfig& config, const fs::path& dir, int frames) {
  const semex::Renderer renderer(config.scene, config.camera, config.sky_class);
  semex::TumSequenceWriter writer(dir, renderer.camera());
  for (int i = 0; i < frames; ++i) {
    semex::Frame f;
    f.id = static_cast<std::uint64_t>(i);
    f.stamp = 0.1 * i;
    renderer.render_frame(pose(i), semex::frame_noise_seed(1, f.id), f);
    writer.write(f);
  }
  writer.close();
}

}  // namespace

int main(int argc, char** argv) {
  fs::path config_file = SEMEX_EXAMPLE_CONFIG;
  fs::path out = "map_sequence_out";
  int frames = 10;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string_view key = argv[i];
    if (key == "--config") {
      config_file = argv[i + 1];
    } else if (key == "--frames") {
      frames = std::atoi(argv[i + 1]);
    } else if (key == "--out") {
      out = argv[i + 1];
    } else {
      std::cerr << "usage: map_sequence [--config FILE] [--frames N] [--out DIR]\n";
      return 2;
    }
  }
  try {
    // A small camera and the oracle segmenter keep the example quick; the shipped network is
    // segmentation.backend=onnx.
    const semex::app::AppConfig config = semex::app::load_app_config(
        config_file, {"camera.width=160", "camera.height=90", "segmentation.backend=oracle"});
    fs::create_directories(out);
    const fs::path sequence = out / "sequence";
    record(config, sequence, frames);

    semex::pipeline::ReplaySource source(sequence);
    const semex::pipeline::MappingChainConfig chain{config.classes, config.segmentation,
                                                    config.projection, config.mapping, 1};
    semex::pipeline::StagedPipeline pipeline(
        config.pipeline, semex::pipeline::MappingComponents::make(chain, source.camera()));
    const semex::pipeline::PipelineResult result = pipeline.run(source);
    if (!result.check.balanced) {
      std::cerr << "frame accounting: " << result.check.description << "\n";
      return 1;
    }
    const fs::path map_file = out / "map.ot";
    const std::size_t leaves = pipeline.map().read([&](const semex::SemanticOcTree& tree) {
      tree.save(map_file);
      return tree.getNumLeafNodes();
    });
    std::cout << "captured " << result.counts.captured << " fused " << result.counts.completed
              << " leaves " << leaves << " map " << map_file.string() << "\n";
    return result.counts.completed > 0 && leaves > 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "map_sequence: " << e.what() << "\n";
    return 1;
  }
}
