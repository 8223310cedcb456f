// The process-wide input and memory bounds (see resource_limits.h).
#include "core/support/resource_limits.h"

#include <atomic>

namespace mpshade {

namespace {
std::atomic<std::uint64_t> input_limit{default_max_input_bytes};
std::atomic<std::uint64_t> memory_limit{default_max_memory_bytes};
}  // namespace

std::uint64_t max_input_bytes() { return input_limit; }
void set_max_input_bytes(std::uint64_t bytes) { input_limit = bytes; }
std::uint64_t max_memory_bytes() { return memory_limit; }
void set_max_memory_bytes(std::uint64_t bytes) { memory_limit = bytes; }

std::string format_mebibytes(std::uint64_t bytes) {
  return "about " + std::to_string((bytes + (1ull << 20) - 1) >> 20) + " MiB";
}

std::optional<std::string> memory_estimate_problem(const std::string& what, std::uint64_t estimated_bytes) {
  if (estimated_bytes <= max_memory_bytes()) return std::nullopt;
  return what + " needs " + format_mebibytes(estimated_bytes) + ", over the memory limit of " +
         std::to_string(max_memory_bytes() >> 20) +
         " MiB: give a smaller size, or raise the limit with --max-memory-mb";
}

}  // namespace mpshade
