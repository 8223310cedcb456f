// mpshade_corpus_generator: writes the generated categories of corpus/ (language, control, lighting,
// generated, extremes, stress) into a root folder, the same bytes on every run (corpus/README.md,
// "Regenerating").
#include <cstdio>
#include <exception>
#include <string>

#include "corpus/generator/corpus_case.h"

int main(int argc, char** argv) {
  if (argc != 2 || std::string(argv[1]).starts_with("-")) {
    std::fprintf(stderr,
                 "usage: mpshade_corpus_generator ROOT\n  writes ROOT/{language,control,lighting,"
                 "generated,extremes,stress}/*.shader_test\n");
    return 2;
  }
  try {
    using namespace mpshade::corpus;
    struct Entry {
      const char* name;
      void (*generate)(Category&);
    };
    const Entry entries[] = {{"language", generate_language}, {"control", generate_control},
                             {"lighting", generate_lighting}, {"generated", generate_random_programs},
                             {"extremes", generate_extremes}, {"stress", generate_stress}};
    for (const Entry& entry : entries) {
      Category category(entry.name);
      entry.generate(category);
      category.write(argv[1]);
      std::printf("%-10s %zu tests\n", entry.name, category.size());
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "mpshade_corpus_generator: error: %s\n", error.what());
    return 3;
  }
  return 0;
}
