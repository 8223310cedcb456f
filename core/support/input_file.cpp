// Bounded reading of input files (see input_file.h).
#include "core/support/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/support/resource_limits.h"

namespace mpshade {

namespace {

std::string over_limit(std::uint64_t size) {
  return "is " + format_mebibytes(size) + ", over the input size limit of " + std::to_string(max_input_bytes() >> 20) +
         " MiB: raise it with --max-input-mb if the file is meant";
}

std::optional<std::string> problem_of(const struct stat& status) {
  if (S_ISDIR(status.st_mode)) return std::string("is a folder, not a file");
  if (!S_ISREG(status.st_mode))
    return std::string("is not a regular file (a device, pipe or socket); mpshade reads only regular files");
  if (static_cast<std::uint64_t>(status.st_size) > max_input_bytes())
    return over_limit(static_cast<std::uint64_t>(status.st_size));
  return std::nullopt;
}

}  // namespace

std::optional<std::string> input_file_problem(const std::filesystem::path& path) {
  struct stat status {};
  if (::stat(path.c_str(), &status) != 0) return std::string(std::strerror(errno));
  return problem_of(status);
}

std::optional<std::string> read_input_file(const std::filesystem::path& path, std::string& contents) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer before fstat can refuse it.
  int descriptor = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (descriptor < 0) return std::string(std::strerror(errno));
  struct stat status {};
  std::optional<std::string> problem;
  if (::fstat(descriptor, &status) != 0) problem = std::string(std::strerror(errno));
  if (!problem) problem = problem_of(status);
  if (!problem) {
    const std::uint64_t limit = max_input_bytes();
    contents.clear();
    contents.reserve(static_cast<std::size_t>(status.st_size));
    char buffer[1 << 16];
    for (;;) {
      ssize_t got = ::read(descriptor, buffer, sizeof buffer);
      if (got < 0) {
        if (errno == EINTR) continue;
        problem = std::string("read error: ") + std::strerror(errno);
        break;
      }
      if (got == 0) break;
      contents.append(buffer, static_cast<std::size_t>(got));
      if (contents.size() > limit) {
        problem = over_limit(contents.size());
        break;
      }
    }
  }
  ::close(descriptor);
  if (problem) contents.clear();
  return problem;
}

}  // namespace mpshade
