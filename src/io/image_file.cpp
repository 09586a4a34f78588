#include "semex/io/image_file.hpp"

#include <opencv2/imgcodecs.hpp>
#include <system_error>

#include "semex/core/atomic_file.hpp"
#include "semex/core/errors.hpp"
#include "semex/core/size_text.hpp"

namespace semex {
namespace {

std::string listed_at(const ImageRef& ref) {
  return " (listed at " + ref.index_file.filename().string() + ":" +
         std::to_string(ref.index_line) + ")";
}

}  // namespace

std::string describe_image_type(int type) {
  static constexpr const char* kDepthNames[] = {
      "8-bit unsigned", "8-bit signed", "16-bit unsigned", "16-bit signed",
      "32-bit signed",  "32-bit float", "64-bit float",    "16-bit float"};
  const int depth = CV_MAT_DEPTH(type);
  const int channels = CV_MAT_CN(type);
  return std::string(kDepthNames[depth]) + ", " + std::to_string(channels) +
         (channels == 1 ? " channel" : " channels");
}

void write_png(const std::filesystem::path& file, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(file.string(), image);
  } catch (const cv::Exception& e) {
    throw IoError(file, std::string("cannot write PNG: ") + e.what());
  }
  if (!ok) throw IoError(file, "cannot write PNG");
}

void require_image_exists(const ImageRef& ref) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(ref.file, ec)) {
    throw IoError(ref.index_file, ref.index_line, "image file not found: " + ref.file.string());
  }
}

cv::Mat read_png(const ImageRef& ref, int expected_type, cv::Size expected_size) {
  require_image_exists(ref);
  cv::Mat image;
  try {
    image = cv::imread(ref.file.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw IoError(ref.file, std::string("cannot decode image: ") + e.what() + listed_at(ref));
  }
  if (image.empty())
    throw IoError(ref.file, "cannot decode image (corrupt or not a PNG?)" + listed_at(ref));
  if (image.type() != expected_type) {
    throw IoError(ref.file, "image is " + describe_image_type(image.type()) + ", expected " +
                                describe_image_type(expected_type) + listed_at(ref));
  }
  if (image.size() != expected_size) {
    throw IoError(ref.file, "image size " + size_text(image.size()) +
                                " does not match the calibration's " + size_text(expected_size) +
                                listed_at(ref));
  }
  return image;
}

void write_png_atomically(const std::filesystem::path& file, const cv::Mat& image) {
  // Errors name the file asked for, not the temporary one beside it.
  replace_file_atomically(file, [&](const std::filesystem::path& tmp) {
    try {
      write_png(tmp, image);
    } catch (const IoError&) {
      throw IoError(file, "cannot write PNG (through a temporary file in its directory)");
    }
  });
}

}  // namespace semex
