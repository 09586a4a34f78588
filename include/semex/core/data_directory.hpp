#pragma once
// Where the shipped configuration (config/) and model (models/) are found at run time. No
// path is compiled in, so an installed prefix can be moved or packaged: the data directory is
// found beside the running executable, as the first of
//   <exe_dir>/../share/semex   an installed binary (<prefix>/bin/semex), or a build-tree
//                              binary one level down (tests/, profiling/)
//   <exe_dir>/share/semex      the build tree's top-level binaries
// that holds config/default.yaml. The build tree mirrors the install layout with
// share/semex/{config,models} as links to the source tree's folders (CMakeLists.txt).

#include <filesystem>
#include <optional>

namespace semex {

// The running executable's directory (/proc/self/exe); empty when it cannot be read.
[[nodiscard]] std::filesystem::path executable_directory();

// The data directory of the running executable (see above); nullopt when there is none, as
// for a program that links the library from outside an installation.
[[nodiscard]] std::optional<std::filesystem::path> find_data_directory();

// `relative` inside the data directory; `relative` itself (to the working directory) when
// there is no data directory, so that a later error names the file that was looked for.
[[nodiscard]] std::filesystem::path data_file(const std::filesystem::path& relative);

}  // namespace semex
