// Runs conformance cases in supervised worker processes, so that one bad case cannot take a run down.
//
// The parent forks N workers (before any GL context exists in it: one OSMesa context per process) and hands
// them work one test at a time over a pipe; each worker answers with one JSON line per case. A worker that
// dies (a signal, an abort, an internal error) or exceeds the per-case timeout is killed if need be and
// replaced, its case becomes a `crash`, `timeout` or `resource-error` verdict naming the case and the cause,
// and the test's remaining precisions go back in the queue. Workers run under an address-space limit, so an
// allocation that runs away becomes `resource-error` instead of taking the machine's memory.
//
// How a worker runs a case is a parameter (`CaseFunctionFactory`): the product passes the real
// `CaseRunner`; tests pass functions that crash, hang or allocate on purpose.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "conformance/runner/case_runner.h"

namespace mpshade::conformance {

// One test of the corpus and the configurations (precisions, for conform) to run it at; a worker runs them in
// this order.
struct WorkItem {
  std::string path;  // the test file
  std::string id;    // its id below the corpus root (corpus_index.h)
  std::vector<CaseConfiguration> configurations;
};

// Runs one case in a worker process. Exceptions are verdicts: std::bad_alloc is `resource-error`,
// InternalError `crash`, anything else `error`; all name the exception's message.
using CaseFunction = std::function<CaseResult(const WorkItem& item, const CaseConfiguration& configuration)>;
// Called once in each worker, after the fork, to make that worker's case function (and its GL context).
using CaseFunctionFactory = std::function<CaseFunction()>;

struct SupervisorOptions {
  int jobs = 1;                      // worker processes
  double timeout_seconds = 300;      // per case; 0 means no timeout
  long long memory_limit_bytes = 0;  // address-space limit of each worker (RLIMIT_AS); 0 means none
  // Called in the parent as each case's result arrives (in completion order), with the number of cases
  // done so far and in all: progress display and failure reports.
  std::function<void(const CaseResult& result, std::size_t done, std::size_t total)> on_result;
};

// Runs every case of `items`; results in item order, each item's in its configurations' order. Fails (with a
// message) only when no worker can be started or a worker cannot set itself up (no GL context).
std::variant<std::vector<CaseResult>, std::string> run_supervised(const std::vector<WorkItem>& items,
                                                                  const CaseFunctionFactory& make_case_function,
                                                                  const SupervisorOptions& options);

// The product's case function: a CaseRunner with these options that reads each test file once per item. `faults`
// (tests and the mutation harness only) are injected into the runner (CaseRunner::inject_faults).
CaseFunctionFactory case_runner_factory(CaseRunnerOptions runner_options, FaultInjection faults = {});

}  // namespace mpshade::conformance
