#include "semex/sim/waypoint_file.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>

#include "semex/core/atomic_file.hpp"
#include "semex/core/errors.hpp"
#include "semex/core/number_text.hpp"
#include "semex/core/text_trim.hpp"

namespace semex {
namespace {

constexpr std::array<const char*, 4> kFieldNames = {"x", "y", "z", "yaw_deg"};

// Splits on commas when there is one (so an empty field between two commas is caught as
// an error rather than silently skipped), else on runs of whitespace.
std::vector<std::string_view> split_waypoint_fields(std::string_view text) {
  if (text.find(',') != std::string_view::npos) return split_at_commas(text);
  return split_at_runs(text, is_ascii_space);
}

// Locale-independent (std::from_chars), the whole field must be the number.
std::optional<std::string> parse_number(std::string_view field, double& out) {
  if (field.empty()) return "empty field";
  const std::optional<double> parsed = parse_double(field);
  if (!parsed) return "'" + std::string(field) + "' is not a number";
  // parse_double turns overflow into +-inf; say which it was.
  if (std::isinf(*parsed) && field.find_first_of("iI") == std::string_view::npos) {
    return "'" + std::string(field) + "' is out of range";
  }
  if (!std::isfinite(*parsed)) return "'" + std::string(field) + "' is not finite";
  out = *parsed;
  return std::nullopt;
}

// Fills `out` from "x y z yaw_deg" or "x,y,z,yaw_deg"; returns what is wrong otherwise.
std::optional<std::string> parse_waypoint(std::string_view text, Waypoint& out) {
  const std::vector<std::string_view> fields = split_waypoint_fields(text);
  if (fields.size() != kFieldNames.size()) {
    return "expected 4 fields (x y z yaw_deg), found " + std::to_string(fields.size());
  }
  std::array<double, 4> values{};
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (auto error = parse_number(fields[i], values[i])) {
      return "field " + std::to_string(i + 1) + " (" + kFieldNames[i] + "): " + *error;
    }
  }
  out.position = Eigen::Vector3d(values[0], values[1], values[2]);
  out.yaw = values[3] * std::numbers::pi / 180.0;
  return std::nullopt;
}

}  // namespace

std::vector<Waypoint> read_waypoint_file(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw IoError(file, "waypoint file does not exist");
  if (std::filesystem::is_directory(file, ec)) {
    throw IoError(file, "is a directory, not a waypoint file");
  }
  std::ifstream in(file);
  if (!in) throw IoError(file, "cannot open waypoint file");

  std::vector<Waypoint> waypoints;
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    std::string_view text = line;
    if (line_number == 1 && text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);  // BOM
    if (const auto hash = text.find('#'); hash != std::string_view::npos) {
      text = text.substr(0, hash);
    }
    text = trim_whitespace(text);
    if (text.empty()) continue;
    Waypoint w;
    if (auto error = parse_waypoint(text, w)) throw IoError(file, line_number, *error);
    waypoints.push_back(w);
  }
  if (in.bad()) throw IoError(file, "read error");
  if (waypoints.empty()) {
    throw IoError(file, "no waypoints (the file holds only blank lines and comments)");
  }
  return waypoints;
}

void write_waypoint_file(const std::filesystem::path& file,
                         const std::vector<Waypoint>& waypoints) {
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    if (!waypoints[i].position.allFinite() || !std::isfinite(waypoints[i].yaw)) {
      throw IoError(file, "waypoint " + std::to_string(i) + " is not finite");
    }
  }
  std::ostringstream out;
  out << "# x y z yaw_deg (metres in the world frame, yaw about z in degrees)\n";
  for (const Waypoint& w : waypoints) {
    out << format_double(w.position.x()) << ' ' << format_double(w.position.y()) << ' '
        << format_double(w.position.z()) << ' ' << format_double(w.yaw * 180.0 / std::numbers::pi)
        << '\n';
  }
  write_file_atomically(file, out.str());
}

Waypoint parse_pose_argument(std::string_view text) {
  Waypoint w;
  if (auto error = parse_waypoint(trim_whitespace(text), w)) {
    throw Error("pose '" + std::string(text) + "': " + *error + "; expected x,y,z,yaw_deg");
  }
  return w;
}

}  // namespace semex
