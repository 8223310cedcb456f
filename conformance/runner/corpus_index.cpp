// Finding the test files of a corpus and naming them (see corpus_index.h).
#include "conformance/runner/corpus_index.h"

#include <algorithm>
#include <filesystem>

#include "core/testfile/test_file.h"

namespace mpshade::conformance {

namespace {

bool is_id_character(char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '/'; }

}  // namespace

CorpusListing list_corpus(const std::string& root) {
  CorpusListing listing;
  std::error_code error;
  if (!std::filesystem::is_directory(root, error)) {
    listing.errors.push_back(root + ": error: not a folder (give the corpus folder, e.g. corpus/)");
    return listing;
  }
  std::filesystem::recursive_directory_iterator walk(root, std::filesystem::directory_options::skip_permission_denied,
                                                     error);
  for (; !error && walk != std::filesystem::recursive_directory_iterator(); walk.increment(error)) {
    const std::filesystem::path& path = walk->path();
    if (!walk->is_regular_file(error) || !testfile::is_test_file_path(path.string())) continue;
    // Lexical, not std::filesystem::relative: that resolves symbolic links with a readlink per file.
    std::string relative = path.lexically_relative(root).generic_string();
    std::string id = relative.substr(0, relative.size() - std::string_view(".shader_test").size());
    if (id.empty() || !std::all_of(id.begin(), id.end(), is_id_character)) {
      listing.errors.push_back(path.string() +
                               ": error: test file names and their folders use only a-z, 0-9 and _ (the name "
                               "becomes a GoogleTest filter); rename it");
      continue;
    }
    listing.entries.push_back({path.string(), id});
  }
  if (error) listing.errors.push_back(root + ": error: cannot list the folder: " + error.message());
  std::sort(listing.entries.begin(), listing.entries.end(),
            [](const CorpusEntry& a, const CorpusEntry& b) { return a.id < b.id; });
  return listing;
}

}  // namespace mpshade::conformance
