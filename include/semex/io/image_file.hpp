#pragma once
// PNG files of a sequence. OpenCV reports most failures by returning an empty image or false;
// these functions turn them into IoErrors that name the file and, when reading, the index line
// that referenced it.

#include <cstddef>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

namespace semex {

// An image file together with the index-file line that listed it, for error messages.
struct ImageRef {
  std::filesystem::path file;        // the PNG
  std::filesystem::path index_file;  // e.g. <dir>/rgb.txt
  std::size_t index_line = 0;        // 1-based
};

// Throws IoError naming the index file, its line and the image when the image does not exist.
void require_image_exists(const ImageRef& ref);

// Writes `image` as PNG. Throws IoError naming `file` when OpenCV fails.
void write_png(const std::filesystem::path& file, const cv::Mat& image);
// As write_png, through a temporary file renamed into place (readers never see half a PNG).
void write_png_atomically(const std::filesystem::path& file, const cv::Mat& image);

// Reads the PNG unchanged (no colour or depth conversion) and checks it. Throws IoError:
// - naming the index file and line when the image does not exist;
// - naming the image when it cannot be decoded, has another type than `expected_type`
//   (e.g. an 8-bit depth PNG), or another size than `expected_size` (the calibration's).
[[nodiscard]] cv::Mat read_png(const ImageRef& ref, int expected_type, cv::Size expected_size);

// "8-bit unsigned, 3 channels" for CV_8UC3: for messages.
[[nodiscard]] std::string describe_image_type(int type);

}  // namespace semex
