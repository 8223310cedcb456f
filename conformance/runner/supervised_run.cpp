// Supervised worker processes for conformance cases (see supervised_run.h).
//
// Protocol: a worker says "ready\n" once it is set up (or "fatal: MESSAGE" when it cannot be); then the
// parent writes "ITEM FIRST\n" (run configurations FIRST… of work item ITEM) to the worker's command pipe, and
// the worker answers one JSON line per case (case_report.h's case_json) on its result pipe. Closing the
// command pipe tells a worker to exit. The parent learns of a crash from the end of the result pipe, and of
// a hang from the time since the worker's last line.
#include "conformance/runner/supervised_run.h"

#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <deque>
#include <new>
#include <optional>

#include "conformance/runner/case_report.h"
#include "core/support/internal_error.h"

namespace mpshade::conformance {

namespace {

using Clock = std::chrono::steady_clock;

bool write_all(int fd, const std::string& text) {
  std::size_t written = 0;
  while (written < text.size()) {
    ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    written += static_cast<std::size_t>(n);
  }
  return true;
}

// A case result that the worker could not produce itself.
CaseResult supervision_verdict(const WorkItem& item, const CaseConfiguration& configuration, CaseStatus status,
                               std::string message) {
  const Precision precision = configuration.precision;
  CaseResult result;
  result.test_id = item.id;
  result.precision = precision;
  result.lut_size = configuration.lut_size != 0 ? configuration.lut_size : select::default_lut_size(precision);
  result.cost_model = configuration.cost_model;
  result.target = configuration.target;
  result.status = status;
  result.message = std::move(message) + "\n";
  result.reproduce =
      "mpshade conform --corpus CORPUS --filter '^" + item.id + "/" + std::string(precision_name(precision)) + "$' -j1";
  return result;
}

// One case in the worker, with exceptions turned into verdicts.
CaseResult run_guarded(const CaseFunction& run_case, const WorkItem& item, const CaseConfiguration& configuration) {
  try {
    return run_case(item, configuration);
  } catch (const std::bad_alloc&) {
    return supervision_verdict(item, configuration, CaseStatus::resource_error,
                               "the case ran out of memory (std::bad_alloc under the worker's memory limit; see "
                               "--memory-limit)");
  } catch (const InternalError& failure) {
    return supervision_verdict(item, configuration, CaseStatus::crash,
                               std::string("internal error of mpshade (a bug): ") + failure.what());
  } catch (const std::exception& failure) {
    return supervision_verdict(item, configuration, CaseStatus::error,
                               std::string("the case threw: ") + failure.what());
  }
}

[[noreturn]] void worker_main(int command_fd, int result_fd, const std::vector<WorkItem>& items,
                              const CaseFunctionFactory& make_case_function, long long memory_limit_bytes) {
  ::signal(SIGPIPE, SIG_DFL);
  // AddressSanitizer reserves terabytes of address space for its shadow memory, so an address-space limit
  // would stop every sanitized worker at start: the asan build runs without one.
#if !defined(__SANITIZE_ADDRESS__)
  if (memory_limit_bytes > 0) {
    rlimit limit{static_cast<rlim_t>(memory_limit_bytes), static_cast<rlim_t>(memory_limit_bytes)};
    ::setrlimit(RLIMIT_AS, &limit);
  }
#else
  (void)memory_limit_bytes;
#endif
  CaseFunction run_case;
  try {
    run_case = make_case_function();
  } catch (const InternalError& failure) {
    write_all(result_fd, std::string("fatal: internal error of mpshade (a bug): ") + failure.what() + "\n");
    std::fflush(nullptr);
    ::_exit(4);
  } catch (const std::exception& failure) {
    write_all(result_fd, std::string("fatal: ") + failure.what() + "\n");
    std::fflush(nullptr);
    ::_exit(4);
  }
  // Set up (GL context, caches): the parent hands out work only now, so a case's timeout is its own time.
  if (!write_all(result_fd, "ready\n")) ::_exit(5);
  std::FILE* commands = ::fdopen(command_fd, "r");
  char line[128];
  while (commands && std::fgets(line, sizeof line, commands)) {
    std::size_t item_index = 0, first = 0;
    if (std::sscanf(line, "%zu %zu", &item_index, &first) != 2 || item_index >= items.size()) break;
    const WorkItem& item = items[item_index];
    for (std::size_t k = first; k < item.configurations.size(); ++k) {
      CaseResult result = run_guarded(run_case, item, item.configurations[k]);
      if (!write_all(result_fd, case_json(result).dump() + "\n")) ::_exit(5);
    }
  }
  std::fflush(nullptr);
  ::_exit(0);
}

std::string describe_exit(int status, bool killed_for_timeout) {
  if (killed_for_timeout) return "killed after the per-case timeout";
  if (WIFSIGNALED(status)) {
    int signal_number = WTERMSIG(status);
    return "killed by signal " + std::to_string(signal_number) + " (" + ::strsignal(signal_number) + ")";
  }
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  return "stopped";
}

struct Worker {
  pid_t pid = -1;
  int command_fd = -1;
  int result_fd = -1;
  std::string buffer;  // result bytes not yet ending in a newline
  // The task in progress: item index and the index of the next precision whose result is awaited.
  bool ready = false;  // set up and waiting for work
  std::optional<std::size_t> item;
  std::size_t next = 0;
  Clock::time_point last_heard;
};

class Supervisor {
 public:
  Supervisor(const std::vector<WorkItem>& items, const CaseFunctionFactory& factory, const SupervisorOptions& options)
      : items_(items), factory_(factory), options_(options) {
    std::size_t slots = 0;
    for (const WorkItem& item : items_) {
      first_slot_.push_back(slots);
      slots += item.configurations.size();
      queue_.push_back({first_slot_.size() - 1, 0});
    }
    results_.resize(slots);
  }

  std::variant<std::vector<CaseResult>, std::string> run() {
    std::size_t jobs = std::max<std::size_t>(1, static_cast<std::size_t>(options_.jobs));
    jobs = std::min(jobs, std::max<std::size_t>(1, items_.size()));
    for (std::size_t k = 0; k < jobs; ++k) {
      if (!start_worker()) return stop_all("cannot start worker processes (fork or pipe failed)");
    }
    while (done_ < results_.size()) {
      for (Worker& worker : workers_)
        if (worker.ready && !worker.item && worker.pid > 0) assign(worker);
      if (workers_.empty() && !queue_.empty() && !start_worker())
        return stop_all("cannot start worker processes (fork or pipe failed)");
      if (!fatal_.empty()) return stop_all(fatal_);
      std::vector<pollfd> polled;
      for (const Worker& worker : workers_) polled.push_back({worker.result_fd, POLLIN, 0});
      int wait_ms = poll_timeout_ms();
      int ready = ::poll(polled.data(), polled.size(), wait_ms);
      if (ready < 0 && errno != EINTR) return stop_all("poll failed while supervising the workers");
      for (std::size_t w = 0; w < workers_.size(); ++w) {
        if (polled[w].revents & (POLLIN | POLLHUP | POLLERR)) read_from(workers_[w]);
      }
      enforce_timeouts();
      replace_ended_workers();
      if (!fatal_.empty()) return stop_all(fatal_);
    }
    stop_all("");
    std::vector<CaseResult> results;
    results.reserve(results_.size());
    for (std::optional<CaseResult>& result : results_) results.push_back(std::move(*result));
    return results;
  }

 private:
  struct Task {
    std::size_t item;
    std::size_t first;
  };

  bool start_worker() {
    int commands[2], results[2];
    if (::pipe(commands) != 0) return false;
    if (::pipe(results) != 0) {
      ::close(commands[0]);
      ::close(commands[1]);
      return false;
    }
    std::fflush(nullptr);
    pid_t pid = ::fork();
    if (pid < 0) return false;
    if (pid == 0) {
      ::close(commands[1]);
      ::close(results[0]);
      for (const Worker& other : workers_) {  // a worker holds only its own pipes
        ::close(other.command_fd);
        ::close(other.result_fd);
      }
      worker_main(commands[0], results[1], items_, factory_, options_.memory_limit_bytes);
    }
    ::close(commands[0]);
    ::close(results[1]);
    Worker worker;
    worker.pid = pid;
    worker.command_fd = commands[1];
    worker.result_fd = results[0];
    worker.last_heard = Clock::now();
    workers_.push_back(std::move(worker));
    return true;
  }

  void assign(Worker& worker) {
    if (queue_.empty()) return;
    Task task = queue_.front();
    queue_.pop_front();
    worker.item = task.item;
    worker.next = task.first;
    worker.last_heard = Clock::now();
    if (!write_all(worker.command_fd, std::to_string(task.item) + " " + std::to_string(task.first) + "\n")) {
      // The worker is gone already; reading its result pipe reports how, and re-queues the task.
      worker.last_heard = Clock::now();
    }
  }

  int poll_timeout_ms() const {
    if (options_.timeout_seconds <= 0) return 1000;
    double soonest = options_.timeout_seconds;
    for (const Worker& worker : workers_) {
      if (!worker.item) continue;
      double waited = std::chrono::duration<double>(Clock::now() - worker.last_heard).count();
      soonest = std::min(soonest, options_.timeout_seconds - waited);
    }
    return std::max(1, static_cast<int>(soonest * 1000) + 1);
  }

  void read_from(Worker& worker) {
    if (worker.pid <= 0) return;
    char chunk[65536];
    ssize_t n = ::read(worker.result_fd, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) return;
    if (n <= 0) {
      worker_ended(worker, false);
      return;
    }
    worker.buffer.append(chunk, static_cast<std::size_t>(n));
    std::size_t newline;
    while ((newline = worker.buffer.find('\n')) != std::string::npos) {
      std::string line = worker.buffer.substr(0, newline);
      worker.buffer.erase(0, newline + 1);
      handle_line(worker, line);
    }
  }

  void handle_line(Worker& worker, const std::string& line) {
    if (line.rfind("fatal: ", 0) == 0) {
      fatal_ = "a worker process could not start: " + line.substr(7);
      return;
    }
    if (line == "ready") {
      worker.ready = true;
      return;
    }
    if (!worker.item) {
      fatal_ = "a worker process sent a result it was not asked for";
      return;
    }
    CaseResult result;
    try {
      result = case_from_json(nlohmann::json::parse(line));
    } catch (const std::exception& failure) {
      fatal_ = std::string("a worker process sent an unreadable result (") + failure.what() + ")";
      return;
    }
    worker.last_heard = Clock::now();
    record(*worker.item, worker.next, std::move(result));
    if (++worker.next == items_[*worker.item].configurations.size()) worker.item.reset();
  }

  void record(std::size_t item, std::size_t precision_index, CaseResult result) {
    std::optional<CaseResult>& slot = results_[first_slot_[item] + precision_index];
    if (slot) return;
    slot = std::move(result);
    ++done_;
    if (options_.on_result) options_.on_result(*slot, done_, results_.size());
  }

  // The worker's process ended (or is killed now for a timeout): its case in progress gets a verdict, the
  // rest of its task goes back in the queue, and a new worker takes its place while work remains.
  void worker_ended(Worker& worker, bool timed_out) {
    if (timed_out) ::kill(worker.pid, SIGKILL);
    int status = 0;
    while (::waitpid(worker.pid, &status, 0) < 0 && errno == EINTR) {
    }
    ::close(worker.command_fd);
    ::close(worker.result_fd);
    if (worker.item) {
      const WorkItem& item = items_[*worker.item];
      const CaseConfiguration& configuration = item.configurations[worker.next];
      CaseStatus verdict = CaseStatus::crash;
      std::string cause = describe_exit(status, timed_out);
      if (timed_out) {
        verdict = CaseStatus::timeout;
        char seconds[32];
        std::snprintf(seconds, sizeof seconds, "%g", options_.timeout_seconds);
        cause = std::string("the case ran longer than the per-case timeout of ") + seconds +
                " s (--timeout); its worker was killed";
      } else if (WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) {
        // Nobody here sent it: the kernel's out-of-memory killer is the usual sender.
        verdict = CaseStatus::resource_error;
        cause = "the worker was killed by SIGKILL while running the case (the kernel's out-of-memory killer sends it)";
      } else {
        cause = "the worker process " + cause + " while running the case";
      }
      record(*worker.item, worker.next, supervision_verdict(item, configuration, verdict, cause));
      if (worker.next + 1 < item.configurations.size()) queue_.push_front({*worker.item, worker.next + 1});
    } else if (!worker.ready && fatal_.empty()) {
      // Dying before it could take work would repeat in every replacement: the run cannot go on.
      fatal_ = "a worker process " + describe_exit(status, false) + " before it was ready";
    }
    worker.pid = -1;  // replace_ended_workers removes it
    worker.item.reset();
  }

  void enforce_timeouts() {
    if (options_.timeout_seconds <= 0) return;
    for (Worker& worker : workers_) {
      double waited = std::chrono::duration<double>(Clock::now() - worker.last_heard).count();
      if (worker.pid > 0 && worker.item && waited > options_.timeout_seconds) worker_ended(worker, true);
    }
  }

  // Ended workers leave; while work remains, as many new ones start as are needed to keep `jobs` busy.
  void replace_ended_workers() {
    std::size_t before = workers_.size();
    std::erase_if(workers_, [](const Worker& worker) { return worker.pid <= 0; });
    std::size_t ended = before - workers_.size();
    for (std::size_t k = 0; k < ended && !queue_.empty() && fatal_.empty(); ++k)
      if (!start_worker()) fatal_ = "cannot restart a worker process (fork or pipe failed)";
  }

  std::variant<std::vector<CaseResult>, std::string> stop_all(const std::string& problem) {
    for (Worker& worker : workers_) {
      ::close(worker.command_fd);  // end of commands: an idle worker exits
      if (!problem.empty()) ::kill(worker.pid, SIGKILL);
    }
    for (Worker& worker : workers_) {
      int status = 0;
      while (::waitpid(worker.pid, &status, 0) < 0 && errno == EINTR) {
      }
      ::close(worker.result_fd);
    }
    workers_.clear();
    return problem;
  }

  const std::vector<WorkItem>& items_;
  const CaseFunctionFactory& factory_;
  const SupervisorOptions& options_;
  std::vector<std::size_t> first_slot_;  // by item: its first result slot
  std::vector<std::optional<CaseResult>> results_;
  std::deque<Task> queue_;
  std::vector<Worker> workers_;
  std::size_t done_ = 0;
  std::string fatal_;
};

}  // namespace

std::variant<std::vector<CaseResult>, std::string> run_supervised(const std::vector<WorkItem>& items,
                                                                  const CaseFunctionFactory& make_case_function,
                                                                  const SupervisorOptions& options) {
  if (items.empty()) return std::vector<CaseResult>{};
  // A worker that dies leaves its pipe half-closed; writing to it must be an error, not a signal.
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  struct sigaction previous {};
  ::sigaction(SIGPIPE, &ignore, &previous);
  Supervisor supervisor(items, make_case_function, options);
  auto outcome = supervisor.run();
  ::sigaction(SIGPIPE, &previous, nullptr);
  return outcome;
}

CaseFunctionFactory case_runner_factory(CaseRunnerOptions runner_options, FaultInjection faults) {
  return [runner_options, faults]() -> CaseFunction {
    auto runner = std::make_shared<CaseRunner>(runner_options);
    runner->inject_faults(faults);
    // The file of the item being run, read once for all its configurations.
    auto current = std::make_shared<std::pair<std::string, std::variant<testfile::TestFile, testfile::ReadFailure>>>();
    return [runner, current](const WorkItem& item, const CaseConfiguration& configuration) {
      if (current->first != item.path || current->first.empty())
        *current = {item.path, testfile::read_test_file(item.path)};
      if (const auto* failure = std::get_if<testfile::ReadFailure>(&current->second)) {
        CaseResult result;
        result.test_id = item.id;
        result.precision = configuration.precision;
        result.lut_size =
            configuration.lut_size != 0 ? configuration.lut_size : select::default_lut_size(configuration.precision);
        result.cost_model = configuration.cost_model;
        result.target = configuration.target;
        result.status = CaseStatus::error;
        result.message = failure->render();
        return result;
      }
      return runner->run(std::get<testfile::TestFile>(current->second), item.id, configuration);
    };
  };
}

}  // namespace mpshade::conformance
