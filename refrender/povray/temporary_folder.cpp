// A self-removing temporary folder made with mkdtemp (temporary_folder.h).
#include "refrender/povray/temporary_folder.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace mpshade::reference::povray {

TemporaryFolder::TemporaryFolder(const std::string& prefix) {
  std::string pattern = (std::filesystem::temp_directory_path() / (prefix + "-XXXXXX")).string();
  if (mkdtemp(pattern.data()) == nullptr)
    throw std::runtime_error("cannot create a temporary folder " + pattern + ": " + std::strerror(errno) +
                             " (set TMPDIR to a writable folder)");
  path_ = pattern;
}

TemporaryFolder::~TemporaryFolder() {
  std::error_code ignored;  // a destructor cannot report; a folder left in TMPDIR is the worst outcome
  std::filesystem::remove_all(path_, ignored);
}

}  // namespace mpshade::reference::povray
