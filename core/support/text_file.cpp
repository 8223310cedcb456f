// Atomic text-file writes (see text_file.h).
#include "core/support/text_file.h"

#include <unistd.h>

#include <fstream>
#include <string>

namespace mpshade {

bool write_text_file_atomically(const std::filesystem::path& path, std::string_view text) {
  // The process id keeps two processes writing the same file from sharing a temporary.
  std::filesystem::path temporary = path;
  temporary += ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(temporary, std::ios::binary);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      return false;
    }
  }
  std::error_code failure;
  std::filesystem::rename(temporary, path, failure);
  if (failure) std::filesystem::remove(temporary, failure);
  return !failure;
}

}  // namespace mpshade
