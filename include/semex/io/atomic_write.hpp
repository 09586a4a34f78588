#pragma once
// Files that readers must never see half-written (results, maps, images for people) are
// written to a temporary file in the same directory and renamed over the target; rename
// within one file system is atomic on POSIX.

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

namespace semex {

// Throws IoError naming the target when writing or renaming fails; the temp file is removed.
void write_text_atomically(const std::filesystem::path& file, const std::string& text);
void write_png_atomically(const std::filesystem::path& file, const cv::Mat& image);

}  // namespace semex
