// Owns every source text the front end reads (files and in-memory buffers) and answers the questions
// diagnostics ask: which line is this, which file included this one.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mpshade::lang {

using FileId = std::uint32_t;
inline constexpr FileId no_file = UINT32_MAX;

// A position in a source file. Lines and columns are 1-based; columns count bytes (like GCC's
// -fdiagnostics-column-unit=byte), so a column is exact for any byte sequence, valid UTF-8 or not.
struct SourceLocation {
  FileId file = no_file;
  std::uint32_t offset = 0;
  std::uint32_t line = 0;
  std::uint32_t column = 0;

  bool valid() const { return file != no_file; }
};

// [begin, end): end is the location just after the last byte. Both in the same file.
struct SourceRange {
  SourceLocation begin;
  SourceLocation end;

  bool valid() const { return begin.valid(); }
  static SourceRange spanning(const SourceRange& first, const SourceRange& last) { return {first.begin, last.end}; }
};

struct SourceFile {
  std::string path;  // as the user (or the #include search) named it
  std::string text;
  std::vector<std::uint32_t> line_starts;  // byte offset of each line's first byte
  SourceLocation included_from;            // the #include directive that opened this file, if any
};

class SourceManager {
 public:
  // Adds a buffer that did not come from disk (tests, fuzzing, the embedded printer's round trips).
  FileId add_buffer(std::string path, std::string text, SourceLocation included_from = {});

  // Reads a file from disk. On failure returns nullopt and sets `error` to the system's reason.
  std::optional<FileId> load_file(const std::string& path, SourceLocation included_from, std::string& error);

  const SourceFile& file(FileId id) const;
  std::size_t file_count() const { return files_.size(); }

  // The text of a 1-based line, without its line terminator.
  std::string_view line_text(FileId id, std::uint32_t line) const;

  // The location of a byte offset (binary search in the line table).
  SourceLocation location_at(FileId id, std::uint32_t offset) const;

 private:
  std::vector<std::unique_ptr<SourceFile>> files_;  // unique_ptr: tokens keep string_views into the text
};

}  // namespace mpshade::lang
