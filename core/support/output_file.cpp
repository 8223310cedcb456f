// Output checks and atomic, fully checked file writes (see output_file.h).
#include "core/support/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

#include "core/support/user_error.h"

namespace mpshade {

namespace {

namespace fs = std::filesystem;

std::string quoted(const fs::path& path) { return "'" + path.string() + "'"; }

std::string kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISFIFO(mode)) return "a named pipe";
  return "not a regular file";
}

// The folder a relative name such as "out.exr" lives in.
fs::path folder_of(const fs::path& path) {
  fs::path parent = path.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

// One spelling for one place: the absolute, lexically normal path with symbolic links of the existing part
// resolved, so that "a/../b.exr" and "./b.exr" compare equal.
fs::path normalised(const fs::path& path) {
  std::error_code error;
  fs::path resolved = fs::weakly_canonical(fs::absolute(path, error), error);
  return error ? fs::absolute(path).lexically_normal() : resolved;
}

bool same_file(const fs::path& a, const fs::path& b) {
  struct stat first {};
  struct stat second {};
  if (::stat(a.c_str(), &first) == 0 && ::stat(b.c_str(), &second) == 0)
    return first.st_dev == second.st_dev && first.st_ino == second.st_ino;
  return normalised(a) == normalised(b);
}

// Writes all of `bytes` to `descriptor`, retrying short writes and interruptions; errno describes a failure.
bool write_all(int descriptor, std::string_view bytes) {
  const char* data = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    ssize_t written = ::write(descriptor, data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
  return true;
}

}  // namespace

std::optional<std::string> output_target_problem(const fs::path& path) {
  if (path.empty()) return std::string("no file name given");
  struct stat status {};
  if (::stat(path.c_str(), &status) == 0) {
    if (!S_ISREG(status.st_mode))
      return "exists and is " + kind_of(status.st_mode) + "; mpshade writes only regular files: give a file name";
  } else if (errno != ENOENT) {
    return std::string(std::strerror(errno));
  }
  const fs::path folder = folder_of(path);
  struct stat folder_status {};
  if (::stat(folder.c_str(), &folder_status) != 0 || !S_ISDIR(folder_status.st_mode))
    return "its folder " + quoted(folder) + " does not exist: create it first";
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    return "cannot write into its folder " + quoted(folder) + ": " + std::strerror(errno);
  return std::nullopt;
}

std::optional<std::string> check_outputs(const std::vector<PlannedOutput>& outputs,
                                         const std::vector<fs::path>& inputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const PlannedOutput& output = outputs[i];
    if (output.path.empty()) continue;  // an output not asked for
    if (std::optional<std::string> problem = output_target_problem(output.path))
      return output.option + " " + quoted(output.path) + ": " + *problem;
    for (const fs::path& input : inputs)
      if (!input.empty() && same_file(output.path, input))
        return output.option + " " + quoted(output.path) + ": is also an input (" + quoted(input) +
               "); writing it would destroy the input: give another file name";
    for (std::size_t j = 0; j < i; ++j)
      if (!outputs[j].path.empty() && same_file(output.path, outputs[j].path))
        return output.option + " " + quoted(output.path) + ": " + outputs[j].option +
               " names the same file; each output needs its own file name";
  }
  return std::nullopt;
}

void write_file_atomically(const fs::path& path, std::string_view bytes) {
  if (std::optional<std::string> problem = output_target_problem(path))
    throw UserError("cannot write " + quoted(path) + ": " + *problem);
  // A symbolic link is followed: the file it names is replaced, the link stays.
  std::error_code ignored;
  fs::path target = fs::is_symlink(path, ignored) ? normalised(path) : path;
  // The temporary sits next to the target so that the rename stays on one file system and is atomic;
  // mkstemp makes its name unique across processes and threads.
  std::string temporary = (folder_of(target) / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
  int descriptor = ::mkstemp(temporary.data());
  if (descriptor < 0) throw UserError("cannot write " + quoted(path) + ": " + std::strerror(errno));
  auto fail = [&](int error_number) {
    if (descriptor >= 0) ::close(descriptor);
    ::unlink(temporary.c_str());
    throw UserError("cannot write " + quoted(path) + ": " + std::strerror(error_number) +
                    " (the previous file, if any, is unchanged)");
  };
  // Regular files get the permissions the user's umask gives new files, as if created by open().
  mode_t mask = ::umask(0);
  ::umask(mask);
  if (::fchmod(descriptor, 0666 & ~mask) != 0) fail(errno);
  if (!write_all(descriptor, bytes)) fail(errno);
  if (::fsync(descriptor) != 0) fail(errno);
  int closing = ::close(descriptor);
  descriptor = -1;
  if (closing != 0) fail(errno);
  if (::rename(temporary.c_str(), target.c_str()) != 0) fail(errno);
}

std::optional<std::string> write_outputs(const std::vector<OutputWrite>& writes) {
  std::string written;
  for (const OutputWrite& write : writes) {
    if (write.output.path.empty()) continue;
    try {
      write.write(write.output.path);
    } catch (const UserError& failure) {
      return write.output.option + ": " + failure.what() +
             (written.empty() ? std::string("; nothing was written") : "; written before it, complete:" + written);
    }
    written += " " + write.output.option + " " + quoted(write.output.path);
  }
  return std::nullopt;
}

bool write_text_file_atomically(const fs::path& path, std::string_view text) {
  try {
    write_file_atomically(path, text);
    return true;
  } catch (const UserError&) {
    return false;
  }
}

}  // namespace mpshade
