// Opening the files a user names as inputs, bounded: only regular files (a device or a pipe could be read
// forever: `mpshade check /dev/zero`), and at most max_input_bytes() (core/support/resource_limits.h).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace mpshade {

// Why `path` cannot be read as an input (missing, not a regular file, over the size limit); nullopt if it can.
// The message does not repeat the path: callers put it where their convention says ("FILE: error: ...").
std::optional<std::string> input_file_problem(const std::filesystem::path& path);

// Reads all of `path` into `contents` after input_file_problem's checks, reading at most the limit even if the
// file grows meanwhile. Returns the problem (as input_file_problem, or the read error), nullopt on success.
std::optional<std::string> read_input_file(const std::filesystem::path& path, std::string& contents);

}  // namespace mpshade
