#include "semex/io/atomic_write.hpp"

#include <unistd.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "semex/core/errors.hpp"

namespace semex {
namespace {

std::filesystem::path temp_beside(const std::filesystem::path& file) {
  // Keep the extension last: OpenCV picks the encoder from it.
  return file.parent_path() / ("." + file.stem().string() + ".tmp" + std::to_string(::getpid()) +
                               file.extension().string());
}

void commit(const std::filesystem::path& tmp, const std::filesystem::path& file) {
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw IoError(file, "cannot rename temporary file into place: " + ec.message());
  }
}

}  // namespace

void write_text_atomically(const std::filesystem::path& file, const std::string& text) {
  const auto tmp = temp_beside(file);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(file, "cannot open for writing");
    out << text;
    out.flush();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw IoError(file, "write failed (disk full?)");
    }
  }
  commit(tmp, file);
}

void write_png_atomically(const std::filesystem::path& file, const cv::Mat& image) {
  const auto tmp = temp_beside(file);
  bool ok = false;
  try {
    ok = cv::imwrite(tmp.string(), image);
  } catch (const cv::Exception& e) {
    ok = false;
  }
  if (!ok) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw IoError(file, "cannot write PNG");
  }
  commit(tmp, file);
}

}  // namespace semex
