// Writing the files a command produces so that no input, device or earlier result is ever destroyed.
//
// Every output of mpshade goes through here (text through write_text_file_atomically, images through
// core/image, which encodes in memory and hands the bytes over):
// - before any work, check_outputs refuses a target that exists and is not a regular file (a device, a folder,
//   a socket: as root, renaming over /dev/null would replace the device), a target whose folder is missing or
//   not writable, an output that is also an input, and two outputs on one path;
// - write_file_atomically writes a temporary file in the target's folder, checks every write, the fsync and
//   the close (a full disk fails here, not later), and renames it over the target only when complete, so a
//   failed write leaves the previous file exactly as it was.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mpshade {

// A file a command will write, with the option that named it (for messages: "--png 'x.png': ...").
struct PlannedOutput {
  std::string option;  // "-o", "--png", "--stats", …
  std::filesystem::path path;
};

// Why `path` cannot be written as an output (nullopt: it can): it exists and is not a regular file, or its
// folder does not exist or is not writable. The message does not repeat the path ("exists and is a device; ...").
std::optional<std::string> output_target_problem(const std::filesystem::path& path);

// Checks every output before any work: each target as output_target_problem, no output on an input's path
// (same file, by identity when both exist, by normalised path otherwise), no two outputs on one path.
// Returns the first problem as a message naming the option, or nullopt.
std::optional<std::string> check_outputs(const std::vector<PlannedOutput>& outputs,
                                         const std::vector<std::filesystem::path>& inputs);

// Writes `bytes` to `path` atomically (above). Throws UserError naming the file and the reason (e.g. "No
// space left on device") when any step fails; `path` is then unchanged and no temporary is left.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

// One output of a command that writes several: where, and the function that writes it (atomically, throwing
// UserError on failure).
struct OutputWrite {
  PlannedOutput output;
  std::function<void(const std::filesystem::path&)> write;
};

// Writes every output asked for (empty paths are skipped) in order, stopping at the first failure. Returns
// nullopt when all were written, else a message naming the failed output and why, and which outputs were
// written before it (each complete) or that none was: a multi-output command writes all or says which it wrote.
std::optional<std::string> write_outputs(const std::vector<OutputWrite>& writes);

// The same for text, reporting failure as false instead of throwing; no file at `path` changed then.
bool write_text_file_atomically(const std::filesystem::path& path, std::string_view text);

}  // namespace mpshade
