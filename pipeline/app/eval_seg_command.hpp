#pragma once
#include <CLI/CLI.hpp>

namespace semex::app {

struct GlobalOptions;
// `semex eval-seg`: scores the configured segmenter on a rendered (or recorded) split and
// writes seg_eval.json, confusion.csv, confusion.png and example pictures.
void add_eval_seg_command(CLI::App& app, const GlobalOptions& global);

}  // namespace semex::app
