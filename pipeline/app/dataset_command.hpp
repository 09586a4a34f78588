#pragma once
#include <CLI/CLI.hpp>
#include <filesystem>
#include <memory>

#include "semex/sim/dataset_sampler.hpp"

namespace semex::app {

struct AppConfig;
struct GlobalOptions;

// The sampler for a split: train and val vary the configured scene with the
// domain_randomization switches; test renders `test_scene` (empty: scenes/shipyard_test.yaml
// beside the root config file) as written, so that training never sees it.
[[nodiscard]] DatasetSampler make_dataset_sampler(const AppConfig& config,
                                                  const std::filesystem::path& config_file,
                                                  DatasetSplit split, std::uint64_t seed,
                                                  const std::filesystem::path& test_scene);
// The scene file a split renders from (the config file for train and val).
[[nodiscard]] std::filesystem::path dataset_scene_file(const std::filesystem::path& config_file,
                                                       DatasetSplit split,
                                                       const std::filesystem::path& test_scene);

// `semex dataset`: renders RGB + label pairs of a split into a dataset directory.
void add_dataset_command(CLI::App& app, const GlobalOptions& global);

}  // namespace semex::app
