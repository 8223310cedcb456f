// A fresh, private folder under the system's temporary folder (TMPDIR), removed with everything in it when
// the object goes: the POV-Ray runner's working folder, and the cross-check tests' texture folders.
#pragma once

#include <filesystem>
#include <string>

namespace mpshade::reference::povray {

class TemporaryFolder {
 public:
  // Creates temp_directory_path()/PREFIX-XXXXXX (mkdtemp: a new name, mode 0700). Throws
  // std::runtime_error naming the folder and the reason when it cannot.
  explicit TemporaryFolder(const std::string& prefix);
  ~TemporaryFolder();
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace mpshade::reference::povray
