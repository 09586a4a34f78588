#pragma once
// Files that readers must never see half-written (results, maps, images, meshes) are written
// to a temporary file in the same directory and renamed over the target; rename within one
// file system is atomic on POSIX, so a reader sees the old file or the new one, never a mix.

#include <filesystem>
#include <functional>
#include <string_view>

namespace semex {

// Calls write(tmp) to produce the content at a temporary path unique to this call (beside
// `file`, keeping its extension so encoders that look at it still work), then renames it
// over `file`. The temporary's data is synced to the disk before the rename and the directory
// after it, so a power cut leaves the old file or the whole new one. If write throws, the
// sync or the rename fails, the temporary is removed and `file` is untouched; a sync or
// rename failure throws IoError naming `file`.
void replace_file_atomically(const std::filesystem::path& file,
                             const std::function<void(const std::filesystem::path& tmp)>& write);

// Writes `bytes` (text or binary) atomically. Throws IoError naming `file`.
void write_file_atomically(const std::filesystem::path& file, std::string_view bytes);

}  // namespace semex
