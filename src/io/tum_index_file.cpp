#include "semex/io/tum_index_file.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <istream>
#include <system_error>

#include "semex/core/errors.hpp"
#include "semex/core/number_text.hpp"
#include "semex/core/text_trim.hpp"

namespace semex {
namespace {

constexpr std::size_t kImageFields = 2;        // timestamp filename
constexpr std::size_t kGroundtruthFields = 8;  // timestamp tx ty tz qx qy qz qw

bool is_separator(char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r'; }

std::vector<std::string_view> split_fields(std::string_view line) {
  return split_at_runs(line, is_separator);
}

// Field `index` (1-based, for the message) as a finite double.
double parse_number(std::string_view field, std::size_t index, const std::filesystem::path& file,
                    std::size_t line) {
  const std::optional<double> parsed = parse_double(field);
  if (!parsed) {
    throw IoError(
        file, line,
        "field " + std::to_string(index) + " '" + std::string(field) + "' is not a number");
  }
  const double value = *parsed;
  if (!std::isfinite(value)) {
    throw IoError(file, line,
                  "field " + std::to_string(index) + " '" + std::string(field) + "' is not finite");
  }
  return value;
}

void check_field_count(const std::vector<std::string_view>& fields, std::size_t expected,
                       const char* layout, const std::filesystem::path& file, std::size_t line) {
  if (fields.size() != expected) {
    throw IoError(file, line,
                  "expected " + std::to_string(expected) + " fields (" + layout + "), got " +
                      std::to_string(fields.size()));
  }
}

template <class Entry>
void check_increasing(const std::vector<Entry>& entries, double stamp,
                      const std::filesystem::path& file, std::size_t line) {
  if (!entries.empty() && !(stamp > entries.back().stamp)) {
    throw IoError(file, line,
                  "timestamp " + format_stamp(stamp) + " is not after the previous one (" +
                      format_stamp(entries.back().stamp) + " at line " +
                      std::to_string(entries.back().line) + ")");
  }
}

// Calls parse(fields, line_number) for every record line (not blank, not a comment).
// Returns true when a last line without newline was dropped.
template <class Parse>
bool for_each_record(std::istream& in, const std::filesystem::path& file, Parse&& parse) {
  std::string text;
  std::size_t line = 0;
  while (std::getline(in, text)) {
    ++line;
    const bool terminated = !in.eof();
    const auto fields = split_fields(text);
    if (fields.empty() || fields.front().front() == '#') continue;
    // A partial last line is what a crash in the middle of a write leaves; its numbers may be
    // cut short and still parse, so it is never used.
    if (!terminated) return true;
    parse(fields, line);
  }
  if (in.bad()) throw IoError(file, line, "read error");
  return false;
}

std::ifstream open_index(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw IoError(file, "index file not found");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw IoError(file, "cannot open index file");
  return in;
}

}  // namespace

TumImageIndex parse_image_index(std::istream& in, const std::filesystem::path& file) {
  TumImageIndex index;
  index.dropped_unterminated_line =
      for_each_record(in, file, [&](const std::vector<std::string_view>& fields, std::size_t line) {
        check_field_count(fields, kImageFields, "timestamp filename", file, line);
        TumImageEntry entry;
        entry.stamp = parse_number(fields[0], 1, file, line);
        check_increasing(index.entries, entry.stamp, file, line);
        entry.file = std::string(fields[1]);
        entry.line = line;
        index.entries.push_back(std::move(entry));
      });
  return index;
}

TumPoseIndex parse_groundtruth(std::istream& in, const std::filesystem::path& file) {
  TumPoseIndex index;
  index.dropped_unterminated_line =
      for_each_record(in, file, [&](const std::vector<std::string_view>& fields, std::size_t line) {
        check_field_count(fields, kGroundtruthFields, "timestamp tx ty tz qx qy qz qw", file, line);
        std::array<double, kGroundtruthFields> v{};
        for (std::size_t i = 0; i < v.size(); ++i)
          v[i] = parse_number(fields[i], i + 1, file, line);
        TumPoseEntry entry;
        entry.stamp = v[0];
        check_increasing(index.entries, entry.stamp, file, line);
        entry.translation = {v[1], v[2], v[3]};
        const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);  // Eigen's order is (w, x, y, z)
        const double norm = q.norm();
        if (std::abs(norm - 1.0) > kQuaternionNormTolerance) {
          throw IoError(file, line,
                        "quaternion (qx qy qz qw) has norm " + format_double(norm) +
                            ", expected 1 within " + format_double(kQuaternionNormTolerance));
        }
        entry.rotation = q.normalized();
        entry.line = line;
        index.entries.push_back(entry);
      });
  return index;
}

TumImageIndex read_image_index(const std::filesystem::path& file) {
  std::ifstream in = open_index(file);
  return parse_image_index(in, file);
}

TumPoseIndex read_groundtruth(const std::filesystem::path& file) {
  std::ifstream in = open_index(file);
  return parse_groundtruth(in, file);
}

std::string image_index_header(std::string_view description) {
  return "# " + std::string(description) + "\n# written by semex\n# timestamp filename\n";
}

std::string groundtruth_header() {
  return "# ground truth trajectory: T_W_C, camera optical frame\n# written by semex\n"
         "# timestamp tx ty tz qx qy qz qw\n";
}

std::string format_stamp(double stamp) {
  // Fixed notation of any finite double fits (at most 309 integer digits).
  std::array<char, 400> buf{};
  const auto [ptr, ec] =
      std::to_chars(buf.data(), buf.data() + buf.size(), stamp, std::chars_format::fixed, 6);
  return ec == std::errc() ? std::string(buf.data(), ptr) : std::string("nan");
}

std::string format_image_line(double stamp, std::string_view file) {
  return format_stamp(stamp) + " " + std::string(file);
}

std::string format_pose_line(double stamp, const Eigen::Isometry3d& T_W_C) {
  Eigen::Quaterniond q(T_W_C.linear());
  q.normalize();
  // q and -q are the same rotation; TUM's convention picks qw >= 0.
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d t = T_W_C.translation();
  std::string line = format_stamp(stamp);
  for (const double v : {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}) {
    line += ' ';
    line += format_double(v);
  }
  return line;
}

}  // namespace semex
