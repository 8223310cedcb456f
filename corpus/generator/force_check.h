// The corpus lint (conformance/lint) applied to a test while the generator writes it: renders the test's fp64
// reference and says what the lint would find. The random programs keep only draws with no finding (a program
// whose argued bounds cannot fail, or whose image is blank or trivial, is drawn again), so the committed corpus
// passes the lint by construction; the bounds themselves are still argued from the program's structure.
#pragma once

#include <memory>
#include <vector>

#include "conformance/lint/corpus_lint.h"
#include "corpus/generator/corpus_case.h"

namespace mpshade::corpus {

// One for the whole run (an OSMesa context is made once): force_check() below.
class ForceCheck {
 public:
  ForceCheck();
  ~ForceCheck();
  ForceCheck(const ForceCheck&) = delete;
  ForceCheck& operator=(const ForceCheck&) = delete;

  // The test's fp64 reference, rendered from the text the category will write.
  image::Image reference(const Case& test);
  // The lint's findings (strict: a divergence that does not diverge counts) on `test`, read back from the text
  // the category will write, so line numbers and spellings are the file's own.
  std::vector<conformance::lint::Finding> findings(const Case& test);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

ForceCheck& force_check();

}  // namespace mpshade::corpus
