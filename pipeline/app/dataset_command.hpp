#pragma once
#include <CLI/CLI.hpp>
#include <filesystem>
#include <memory>

#include "semex/sim/dataset_sampler.hpp"

namespace semex::app {

struct AppConfig;
struct GlobalOptions;

// The sampler for a split: train and val vary their scene with the domain_randomization
// switches; test renders its scene as written, so that training never sees it. The scene is
// `scene_file` when given (a file holding only a `scene` map, as config/scenes/*.yaml);
// otherwise the configured scene for train and val, scenes/shipyard_test.yaml beside the root
// config file for test.
[[nodiscard]] DatasetSampler make_dataset_sampler(const AppConfig& config,
                                                  const std::filesystem::path& config_file,
                                                  DatasetSplit split, std::uint64_t seed,
                                                  const std::filesystem::path& scene_file);
// The scene file a split renders from (the root config file for train and val without
// `scene_file`).
[[nodiscard]] std::filesystem::path dataset_scene_file(const std::filesystem::path& config_file,
                                                       DatasetSplit split,
                                                       const std::filesystem::path& scene_file);

// `semex dataset`: renders RGB + label pairs of a split into a dataset directory.
void add_dataset_command(CLI::App& app, const GlobalOptions& global);

}  // namespace semex::app
