// Counting a corpus's passes, the baseline file and the gate's comparison (see pass_count_gate.h).
#include "perf/pass_count_gate.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "conformance/runner/corpus_index.h"
#include "core/render/multipass_render.h"
#include "core/select/target.h"
#include "core/support/precision.h"
#include "core/testfile/test_file.h"

namespace mpshade::perf {

namespace {

using CountKey = std::tuple<std::string, std::string, int>;  // test, target, precision order

int precision_order(const std::string& name) {
  std::optional<Precision> precision = parse_precision(name);
  return precision ? static_cast<int>(*precision) : 99;
}

CountKey key_of(const PassCount& count) { return {count.test, count.target, precision_order(count.precision)}; }

void sort_counts(std::vector<PassCount>& counts) {
  std::sort(counts.begin(), counts.end(), [](const PassCount& a, const PassCount& b) { return key_of(a) < key_of(b); });
}

bool is_name(const std::string& text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '/';
  });
}

// A target name, configured ones included ("glsl:instructions=20:textures=2").
bool is_target_name(const std::string& text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == ':' || c == '=';
  });
}

}  // namespace

std::vector<std::string> gated_targets() {
  std::vector<std::string> targets = select::target_names();
  targets.push_back(select::configured_target_name("glsl", select::perf_reference_limits));
  return targets;
}

std::variant<CorpusPassCounts, std::string> count_corpus_passes(const std::string& corpus) {
  conformance::CorpusListing listing = conformance::list_corpus(corpus);
  if (!listing.errors.empty()) {
    std::string problems;
    for (const std::string& problem : listing.errors) problems += (problems.empty() ? "" : "\n") + problem;
    return problems;
  }
  if (listing.entries.empty()) return "--corpus '" + corpus + "': holds no *.shader_test file";
  CorpusPassCounts result;
  for (const conformance::CorpusEntry& entry : listing.entries) {
    auto read = testfile::read_test_file(entry.path);
    if (const auto* failure = std::get_if<testfile::ReadFailure>(&read)) {
      result.errors.push_back(failure->render());
      continue;
    }
    const scene::SceneRequest request = testfile::scene_request(std::get<testfile::TestFile>(read));
    std::map<Precision, int> gl12_passes;  // the default target comes first in target_names()
    for (const std::string& target : gated_targets())
      for (Precision precision : all_precisions) {
        render::MultipassSettings settings;
        settings.target = target;
        settings.precision = precision;
        auto compiled = render::compile_request(request, settings);
        const std::string precision_text(precision_name(precision));
        if (const auto* failure = std::get_if<render::RenderFailure>(&compiled)) {
          result.errors.push_back(entry.id + " on " + target + " at " + precision_text + ": the compiler failed:\n" +
                                  failure->messages);
          continue;
        }
        const auto& request_compiled = std::get<render::CompiledRequest>(compiled);
        const int passes = render::pass_count(request_compiled);
        // A target that runs a whole shader in one pass must do so for every test: the count is the shaders'.
        if (select::find_target(target)->capabilities().whole_shader_in_one_pass &&
            passes != static_cast<int>(request_compiled.shaders.size()))
          result.errors.push_back(entry.id + " on " + target + " at " + precision_text + ": " + std::to_string(passes) +
                                  " passes for " + std::to_string(request_compiled.shaders.size()) +
                                  " surface shaders, where the target draws each in one pass");
        if (target == select::default_target_name) gl12_passes[precision] = passes;
        // A target that folds gl12's passes must never draw more of them.
        if (select::find_target(target)->capabilities().never_more_passes_than_gl12 && gl12_passes.count(precision) &&
            passes > gl12_passes[precision])
          result.errors.push_back(entry.id + " on " + target + " at " + precision_text + ": " + std::to_string(passes) +
                                  " passes, more than gl12's " + std::to_string(gl12_passes[precision]));
        result.counts.push_back({entry.id, target, precision_text, passes});
      }
  }
  sort_counts(result.counts);
  return result;
}

std::string baseline_line(const std::string& test, const std::string& target, const std::string& precision,
                          int passes) {
  return test + " " + target + " " + precision + " " + std::to_string(passes);
}

std::string baseline_text(std::vector<PassCount> counts) {
  sort_counts(counts);
  std::string text =
      "# mpshade pass-count baseline: TEST TARGET PRECISION PASSES, one line per corpus test x target x precision.\n"
      "# `mpshade perf passcount` fails when a count rises above its line; `--update` rewrites this file.\n";
  for (const PassCount& count : counts)
    text += baseline_line(count.test, count.target, count.precision, count.passes) + "\n";
  return text;
}

std::variant<std::vector<PassCount>, std::string> parse_baseline(const std::string& path, const std::string& text) {
  std::vector<PassCount> counts;
  std::map<CountKey, int> lines_of;
  std::istringstream in(text);
  std::string line;
  int line_number = 0;
  auto error = [&](std::size_t column, const std::string& message) {
    return path + ":" + std::to_string(line_number) + ":" + std::to_string(column + 1) + ": error: " + message;
  };
  while (std::getline(in, line)) {
    ++line_number;
    std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::vector<std::pair<std::size_t, std::string>> fields;  // column, text
    for (std::size_t at = first; at < line.size();) {
      std::size_t end = line.find_first_of(" \t\r", at);
      if (end == std::string::npos) end = line.size();
      fields.emplace_back(at, line.substr(at, end - at));
      at = line.find_first_not_of(" \t\r", end);
      if (at == std::string::npos) break;
    }
    if (fields.size() != 4)
      return error(first, "expected four fields, TEST TARGET PRECISION PASSES; found " + std::to_string(fields.size()));
    PassCount count{fields[0].second, fields[1].second, fields[2].second, 0};
    if (!is_name(count.test)) return error(fields[0].first, "'" + count.test + "' is not a corpus test id");
    if (!is_target_name(count.target)) return error(fields[1].first, "'" + count.target + "' is not a target name");
    if (!parse_precision(count.precision))
      return error(fields[2].first, "'" + count.precision + "' is not a precision (rgba8, fp16 or fp32)");
    const std::string& passes = fields[3].second;
    if (passes.empty() || passes.size() > 6 || !std::all_of(passes.begin(), passes.end(), ::isdigit))
      return error(fields[3].first, "'" + passes + "' is not a pass count (a non-negative integer)");
    count.passes = std::stoi(passes);
    auto [where, inserted] = lines_of.emplace(key_of(count), line_number);
    if (!inserted)
      return error(first, "a second line for " + count.test + " " + count.target + " " + count.precision +
                              " (the first is line " + std::to_string(where->second) + ")");
    counts.push_back(count);
  }
  return counts;
}

std::variant<std::vector<PassCount>, std::string> read_baseline(const std::string& path) {
  std::ifstream in(path);
  if (!in) return "--baseline '" + path + "': cannot read the file (`--update` writes it)";
  std::ostringstream text;
  text << in.rdbuf();
  return parse_baseline(path, text.str());
}

GateResult compare_pass_counts(const std::vector<PassCount>& baseline, const std::vector<PassCount>& current) {
  std::map<CountKey, const PassCount*> old_counts, new_counts;
  for (const PassCount& count : baseline) old_counts[key_of(count)] = &count;
  for (const PassCount& count : current) new_counts[key_of(count)] = &count;
  GateResult result;
  for (const auto& [key, count] : new_counts) {
    auto old = old_counts.find(key);
    if (old == old_counts.end()) {
      result.added.push_back({count->test, count->target, count->precision, std::nullopt, count->passes});
    } else if (count->passes > old->second->passes) {
      result.rises.push_back({count->test, count->target, count->precision, old->second->passes, count->passes});
    } else if (count->passes < old->second->passes) {
      result.drops.push_back({count->test, count->target, count->precision, old->second->passes, count->passes});
    }
  }
  for (const auto& [key, count] : old_counts)
    if (new_counts.count(key) == 0)
      result.removed.push_back({count->test, count->target, count->precision, count->passes, std::nullopt});
  return result;
}

}  // namespace mpshade::perf
