// The tests of a corpus folder: every *.shader_test below it, in a stable (sorted) order, each with its id
// (its path below the root without the extension, e.g. "language/add_beyond_one"), which names the case
// in ctest, JUnit and JSON. File and folder names are restricted to [a-z0-9_] so that every id is a valid
// GoogleTest filter (gtest reads '-' and ':' as operators); other names are listed as errors.
#pragma once

#include <string>
#include <vector>

namespace mpshade::conformance {

struct CorpusEntry {
  std::string path;  // as found (root joined with the relative path)
  std::string id;
};

struct CorpusListing {
  std::vector<CorpusEntry> entries;
  std::vector<std::string> errors;  // "PATH: error: ..." for names outside [a-z0-9_], an unreadable root
};

CorpusListing list_corpus(const std::string& root);

}  // namespace mpshade::conformance
