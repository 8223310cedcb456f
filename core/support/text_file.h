// Writing a text file so that readers never see half of it: write a temporary name beside it, then rename.
#pragma once

#include <filesystem>
#include <string_view>

namespace mpshade {

// Writes `text` to `path` atomically; false (and no file at `path` changed) when it cannot be written.
bool write_text_file_atomically(const std::filesystem::path& path, std::string_view text);

}  // namespace mpshade
