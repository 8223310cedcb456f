// Runs a whole corpus, or the part a filter keeps, at chosen precisions: in this process or in N worker
// processes (forked before any GL context exists: one OSMesa context per process), each handed whole tests
// so that a test's reference is rendered once for all its precisions. `mpshade conform` and `mpshade sweep`
// both run cases through this one function.
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "conformance/runner/case_runner.h"

namespace mpshade::conformance {

struct CorpusRunOptions {
  std::string corpus = "corpus";
  std::vector<Precision> precisions;  // empty: all three
  std::string filter;                 // ECMAScript regex over "ID/PRECISION"; empty keeps every case
  bool quick = false;                 // only the tests marked quick
  std::string artifacts;              // failure images are written below it (none when empty)
  int jobs = 1;                       // worker processes
  bool report_failures = true;        // print each failing case to stderr as it happens
};

// The results in corpus order, or what made the run impossible (a bad filter, an unreadable corpus, no case
// selected, a worker that died), as one message naming the option or file.
std::variant<std::vector<CaseResult>, std::string> run_corpus(const CorpusRunOptions& options);

}  // namespace mpshade::conformance
