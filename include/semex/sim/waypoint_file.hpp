#pragma once
// Waypoint files and the CLI's --pose argument.
//
// A waypoint file is plain text, one waypoint per line: `x y z yaw_deg` (metres in W,
// yaw about W z in degrees), fields separated by whitespace or by commas. `#` starts a
// comment; blank lines are ignored. In memory the yaw is in radians (Waypoint).
//
//   # survey leg along the vessel
//   0, 0, 2, 0
//   10 0 2 90   # turn to face the hull

#include <filesystem>
#include <string_view>
#include <vector>

#include "semex/core/waypoint.hpp"

namespace semex {

// Throws IoError naming the file (and the 1-based line) when the file cannot be read,
// when a line does not hold exactly four numbers, when a number is unparsable or not
// finite, and when the file holds no waypoint at all.
[[nodiscard]] std::vector<Waypoint> read_waypoint_file(const std::filesystem::path& file);

// Writes `waypoints` in the format read_waypoint_file() reads, with a header comment.
// The file is written beside the target and renamed over it, so a reader never sees half
// a file. Throws IoError when it cannot be written or a waypoint is not finite.
void write_waypoint_file(const std::filesystem::path& file, const std::vector<Waypoint>& waypoints);

// Parses "x,y,z,yaw_deg" (spaces around the commas allowed), e.g. "1.5,0,2,-90".
// Throws semex::Error saying what is wrong and quoting the argument.
[[nodiscard]] Waypoint parse_pose_argument(std::string_view text);

}  // namespace semex
