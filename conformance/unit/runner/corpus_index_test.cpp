// Listing a corpus: every *.shader_test below the root, sorted by id, other files ignored, names outside
// [a-z0-9_] reported (they would not be valid GoogleTest filters).
#include "conformance/runner/corpus_index.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace mpshade::conformance {
namespace {

using ::testing::HasSubstr;

TEST(CorpusIndex, ListsTestFilesSortedByIdAndRefusesBadNames) {
  std::filesystem::path root =
      std::filesystem::temp_directory_path() / ("corpus_index_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(root);
  for (const char* file :
       {"b/two.shader_test", "a/one.shader_test", "a/sub/three.shader_test", "a/notes.txt", "c/Bad-Name.shader_test"}) {
    std::filesystem::create_directories((root / file).parent_path());
    std::ofstream(root / file) << "x";
  }
  CorpusListing listing = list_corpus(root.string());
  ASSERT_EQ(listing.entries.size(), 3u);
  EXPECT_EQ(listing.entries[0].id, "a/one");
  EXPECT_EQ(listing.entries[1].id, "a/sub/three");
  EXPECT_EQ(listing.entries[2].id, "b/two");
  EXPECT_EQ(listing.entries[2].path, (root / "b/two.shader_test").string());
  ASSERT_EQ(listing.errors.size(), 1u);
  EXPECT_THAT(listing.errors[0], HasSubstr("Bad-Name.shader_test: error: test file names and their folders use only"));
  EXPECT_THAT(list_corpus((root / "missing").string()).errors.at(0), HasSubstr("not a folder"));
  std::filesystem::remove_all(root);
}

}  // namespace
}  // namespace mpshade::conformance
