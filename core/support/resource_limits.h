// The process-wide bounds on what user input may make mpshade read or allocate, so that no input runs
// unbounded (`mpshade check /dev/zero`) or exhausts memory before saying why.
//
// Both are set once from the command line (--max-input-mb and --max-memory-mb of every subcommand, cli/main.cpp)
// and read wherever a file is opened (core/support/input_file.h, core/image) or a large image or table is about
// to be allocated (core/render, refrender).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace mpshade {

// 256 MiB: far above any shader, test file or texture of the corpus, far below this machine's memory.
inline constexpr std::uint64_t default_max_input_bytes = 256ull << 20;
// 4 GiB: a 4096x4096 fp32 frame with a few texture variables fits; 16384x16384 does not.
inline constexpr std::uint64_t default_max_memory_bytes = 4096ull << 20;

std::uint64_t max_input_bytes();
void set_max_input_bytes(std::uint64_t bytes);
std::uint64_t max_memory_bytes();
void set_max_memory_bytes(std::uint64_t bytes);

// "about 37 MiB": how messages print sizes.
std::string format_mebibytes(std::uint64_t bytes);

// When `estimated_bytes` (what `what` needs, e.g. "a 16384x16384 reference image") is over max_memory_bytes(),
// the message saying so and what to do; nullopt when it fits.
std::optional<std::string> memory_estimate_problem(const std::string& what, std::uint64_t estimated_bytes);

}  // namespace mpshade
