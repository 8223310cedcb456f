// Source buffers and their line tables.
#include "core/lang/source_manager.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/support/input_file.h"
#include "core/support/internal_error.h"

namespace mpshade::lang {

namespace {

std::vector<std::uint32_t> compute_line_starts(std::string_view text) {
  std::vector<std::uint32_t> starts{0};
  for (std::uint32_t offset = 0; offset < text.size(); ++offset) {
    // "\r\n" counts as one terminator; a lone "\r" also ends a line (old Mac files).
    if (text[offset] == '\n' || (text[offset] == '\r' && (offset + 1 >= text.size() || text[offset + 1] != '\n'))) {
      starts.push_back(offset + 1);
    }
  }
  return starts;
}

}  // namespace

FileId SourceManager::add_buffer(std::string path, std::string text, SourceLocation included_from) {
  // Offsets are 32-bit; the CLI refuses larger files before they get here.
  MPSHADE_ASSERT(text.size() < UINT32_MAX, "source buffer larger than 4 GiB");
  auto file = std::make_unique<SourceFile>();
  file->path = std::move(path);
  file->text = std::move(text);
  file->line_starts = compute_line_starts(file->text);
  file->included_from = included_from;
  files_.push_back(std::move(file));
  return static_cast<FileId>(files_.size() - 1);
}

std::optional<FileId> SourceManager::load_file(const std::string& path, SourceLocation included_from,
                                               std::string& error) {
  // Bounded: a regular file of at most max_input_bytes() (far below the 32-bit offsets' 4 GiB).
  std::string text;
  if (std::optional<std::string> problem = read_input_file(path, text)) {
    error = *problem;
    return std::nullopt;
  }
  return add_buffer(path, std::move(text), included_from);
}

const SourceFile& SourceManager::file(FileId id) const {
  MPSHADE_ASSERT(id < files_.size(), "unknown file id " + std::to_string(id));
  return *files_[id];
}

std::string_view SourceManager::line_text(FileId id, std::uint32_t line) const {
  const SourceFile& source = file(id);
  if (line == 0 || line > source.line_starts.size()) return {};
  std::uint32_t begin = source.line_starts[line - 1];
  std::uint32_t end = line < source.line_starts.size() ? source.line_starts[line] : source.text.size();
  std::string_view text(source.text.data() + begin, end - begin);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.remove_suffix(1);
  return text;
}

SourceLocation SourceManager::location_at(FileId id, std::uint32_t offset) const {
  const SourceFile& source = file(id);
  auto after = std::upper_bound(source.line_starts.begin(), source.line_starts.end(), offset);
  auto line_index = static_cast<std::uint32_t>(after - source.line_starts.begin() - 1);
  return SourceLocation{id, offset, line_index + 1, offset - source.line_starts[line_index] + 1};
}

}  // namespace mpshade::lang
