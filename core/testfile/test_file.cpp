// Reading, validating and writing shader test files (format: corpus/README.md).
#include "core/testfile/test_file.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/scene/scene_settings.h"
#include "core/select/target.h"
#include "core/support/input_file.h"
#include "core/support/internal_error.h"

namespace mpshade::testfile {

namespace {

constexpr std::array<std::string_view, 5> metric_names = {"max-abs", "mean-abs", "rmse", "flip-mean", "stored-max-abs"};
constexpr std::array<std::string_view, 3> non_finite_rule_names = {"reference", "forbid", "match"};

std::string_view trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r')) text.remove_suffix(1);
  return text;
}

std::vector<std::string_view> words(std::string_view text) {
  std::vector<std::string_view> result;
  size_t start = 0;
  while (start < text.size()) {
    while (start < text.size() && text[start] == ' ') ++start;
    size_t end = text.find(' ', start);
    if (end == std::string_view::npos) end = text.size();
    if (end > start) result.push_back(text.substr(start, end - start));
    start = end;
  }
  return result;
}

std::optional<double> parse_limit(std::string_view text) {
  double value = 0;
  auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value) || value < 0)
    return std::nullopt;
  return value;
}

std::string shortest(double value) {
  char buffer[64];
  auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value);
  MPSHADE_ASSERT(error == std::errc(), "number formatting failed");
  std::string text(buffer, end);
  // "1e-04" → "1e-4", "1e+20" → "1e20": as people write them.
  size_t exponent = text.find('e');
  if (exponent != std::string::npos) {
    size_t digits = exponent + 1;
    if (text[digits] == '+') text.erase(digits, 1);
    if (text[digits] == '-') ++digits;
    while (digits + 1 < text.size() && text[digits] == '0') text.erase(digits, 1);
  }
  return text;
}

enum class SectionKind { test, scene, surface, light_shader, expect };

class Reader {
 public:
  Reader(const std::string& path, std::string_view text) : path_(path), text_(text) { test_.path = path; }

  std::variant<TestFile, ReadFailure> read() {
    split_lines();
    size_t index = 0;
    // Before the first section: blank lines and comments only.
    while (index < lines_.size() && !is_header(lines_[index])) {
      std::string_view line = trim(lines_[index]);
      if (!line.empty() && line.front() != '#')
        error(static_cast<int>(index) + 1, 1, "text before the first section; a test file begins with [test]");
      ++index;
    }
    while (index < lines_.size()) {
      size_t header = index++;
      size_t end = index;
      while (end < lines_.size() && !is_header(lines_[end])) ++end;
      section(static_cast<int>(header) + 1, lines_[header], header + 1, end);
      index = end;
    }
    finish();
    if (!failure_.errors.empty()) return failure_;
    return std::move(test_);
  }

 private:
  static bool is_header(std::string_view line) { return !line.empty() && line.front() == '['; }

  void split_lines() {
    size_t start = 0;
    while (start <= text_.size()) {
      size_t end = text_.find('\n', start);
      if (end == std::string_view::npos) {
        if (start < text_.size()) lines_.push_back(text_.substr(start));
        break;
      }
      lines_.push_back(text_.substr(start, end - start));
      start = end + 1;
    }
  }

  void error(int line, int column, const std::string& message) {
    failure_.errors.push_back(path_ + ":" + std::to_string(line) + ":" + std::to_string(column) +
                              ": error: " + message);
  }

  void section(int line_number, std::string_view header_line, size_t first, size_t end) {
    std::string_view header = trim(header_line);
    if (header.back() != ']') {
      error(line_number, static_cast<int>(header.size()) + 1, "section header without its closing ']'");
      return;
    }
    std::vector<std::string_view> parts = words(header.substr(1, header.size() - 2));
    if (parts.empty()) {
      error(line_number, 1,
            "empty section header; sections are [test], [scene], [surface], [light-shader], [expect P...]");
      return;
    }
    std::string_view name = parts.front();
    std::vector<std::string_view> arguments(parts.begin() + 1, parts.end());
    if (name == "test" || name == "scene") {
      bool& seen = name == "test" ? seen_test_ : seen_scene_;
      if (seen) error(line_number, 2, "a second [" + std::string(name) + "] section; each test has one");
      seen = true;
      if (!arguments.empty()) error(line_number, 2, "[" + std::string(name) + "] takes no arguments");
      key_values(first, end, name == "test" ? SectionKind::test : SectionKind::scene, nullptr);
    } else if (name == "surface" || name == "light-shader") {
      ShaderSection shader = source(first, end);
      if (name == "surface") {
        if (!arguments.empty()) error(line_number, 2, "[surface] takes no arguments");
        test_.surfaces.push_back(shader);
      } else {
        if (!arguments.empty()) {
          if (arguments.size() != 2 || arguments[0] != "at") {
            error(line_number, 2, "expected [light-shader] or [light-shader at X,Y,Z]");
          } else {
            auto numbers = scene::parse_numbers(arguments[1], 3);
            if (const auto* problem = std::get_if<std::string>(&numbers)) {
              error(line_number, column_of(header_line, arguments[1]), "light placement: " + *problem);
            } else {
              const auto& v = std::get<std::vector<double>>(numbers);
              shader.placement = scene::Vec3{v[0], v[1], v[2]};
            }
          }
        }
        test_.light_shaders.push_back(shader);
      }
      if (trim(shader.source).empty()) error(line_number, 2, "[" + std::string(name) + "] section without ISL source");
    } else if (name == "expect") {
      Expectation expectation;
      expectation.line = line_number;
      std::vector<Precision> precisions;
      if (arguments.empty())
        error(line_number, 2, "[expect] names its precisions: [expect rgba8 fp16 fp32] or [expect all]");
      for (std::string_view argument : arguments) {
        if (argument == "all") {
          precisions.insert(precisions.end(), all_precisions.begin(), all_precisions.end());
        } else if (std::optional<Precision> precision = parse_precision(argument)) {
          precisions.push_back(*precision);
        } else {
          error(line_number, column_of(header_line, argument),
                "unknown precision '" + std::string(argument) + "'; expected rgba8, fp16, fp32 or all");
        }
      }
      key_values(first, end, SectionKind::expect, &expectation);
      for (Precision precision : precisions) {
        auto& slot = test_.expectations[static_cast<size_t>(precision)];
        if (slot) {
          error(line_number, 2,
                "a second expectation for " + std::string(precision_name(precision)) + " (the first is at line " +
                    std::to_string(slot->line) + ")");
        } else {
          slot = expectation;
        }
      }
    } else {
      error(line_number, 2,
            "unknown section [" + std::string(name) +
                "]; sections are [test], [scene], [surface], [light-shader], [expect P...]");
    }
  }

  static int column_of(std::string_view line, std::string_view part) {
    return static_cast<int>(part.data() - line.data()) + 1;
  }

  ShaderSection source(size_t first, size_t end) {
    while (end > first && trim(lines_[end - 1]).empty()) --end;  // blank lines between sections
    ShaderSection shader;
    shader.first_line = static_cast<int>(first) + 1;
    for (size_t i = first; i < end; ++i) {
      shader.source.append(lines_[i]);
      shader.source.push_back('\n');
    }
    return shader;
  }

  void key_values(size_t first, size_t end, SectionKind kind, Expectation* expectation) {
    for (size_t i = first; i < end; ++i) {
      std::string_view raw = lines_[i];
      std::string_view line = trim(raw);
      int number = static_cast<int>(i) + 1;
      if (line.empty() || line.front() == '#') continue;
      size_t colon = line.find(':');
      if (colon == std::string_view::npos) {
        error(number, column_of(raw, line), "expected 'key: value', got '" + std::string(line) + "'");
        continue;
      }
      std::string_view key = trim(line.substr(0, colon));
      std::string_view value = trim(line.substr(colon + 1));
      int value_column = value.empty() ? static_cast<int>(raw.size()) + 1 : column_of(raw, value);
      int key_column = column_of(raw, line);
      if (value.empty()) {
        error(number, value_column, "'" + std::string(key) + "' has no value");
        continue;
      }
      switch (kind) {
        case SectionKind::test: test_key(number, key, key_column, value, value_column); break;
        case SectionKind::scene: scene_key(number, key, key_column, value, value_column); break;
        default: expect_key(number, key, key_column, value, value_column, *expectation); break;
      }
    }
  }

  bool once(std::string_view key, int line, int column) {
    std::string name(key);
    if (seen_keys_.find("|" + name + "|") != std::string::npos) {
      error(line, column, "'" + name + "' given twice in this test");
      return false;
    }
    seen_keys_ += "|" + name + "|";
    return true;
  }

  void test_key(int line, std::string_view key, int key_column, std::string_view value, int value_column) {
    if (key == "purpose") {
      if (once("purpose", line, key_column)) test_.purpose = std::string(value);
    } else if (key == "dialect") {
      if (value != "isl" && value != "isl+") {
        error(line, value_column, "dialect '" + std::string(value) + "': expected isl or isl+");
      } else if (once("dialect", line, key_column)) {
        test_.dialect = std::string(value);
      }
    } else if (key == "quick") {
      if (value != "yes" && value != "no") {
        error(line, value_column, "quick '" + std::string(value) + "': expected yes or no");
      } else if (once("quick", line, key_column)) {
        test_.quick = value == "yes";
      }
    } else if (key == "constant") {
      if (once("constant", line, key_column)) test_.constant = std::string(value);
    } else {
      error(line, key_column,
            "unknown key '" + std::string(key) + "' in [test]; keys are purpose, dialect, quick, constant");
    }
  }

  template <typename T>
  bool check(const scene::Parsed<T>& parsed, int line, int column, std::string_view key) {
    if (const auto* problem = std::get_if<std::string>(&parsed)) {
      error(line, column, std::string(key) + ": " + *problem);
      return false;
    }
    return true;
  }

  void scene_key(int line, std::string_view key, int key_column, std::string_view value, int value_column) {
    std::string text(value);
    if (key == "size") {
      if (check(scene::parse_image_size(value), line, value_column, key) && once(key, line, key_column))
        test_.size = text;
    } else if (key == "geometry") {
      if (check(scene::parse_geometry_setting(value), line, value_column, key) && once(key, line, key_column))
        test_.geometry = text;
    } else if (key == "light") {
      if (check(scene::parse_light_setting(value), line, value_column, key)) test_.lights.push_back(text);
    } else if (key == "param") {
      if (check(scene::parse_parameter_setting(value), line, value_column, key)) test_.parameters.push_back(text);
    } else if (key == "frame") {
      int frame = -1;
      auto [end, problem] = std::from_chars(value.data(), value.data() + value.size(), frame);
      if (problem != std::errc() || end != value.data() + value.size() || frame < 0) {
        error(line, value_column, "frame '" + text + "': expected a whole number ≥ 0");
      } else if (once(key, line, key_column)) {
        test_.frame = frame;
      }
    } else {
      error(line, key_column,
            "unknown key '" + std::string(key) + "' in [scene]; keys are size, geometry, light, param, frame");
    }
  }

  void expect_key(int line, std::string_view key, int key_column, std::string_view value, int value_column,
                  Expectation& expectation) {
    if (std::optional<Metric> metric = parse_metric(key)) {
      std::optional<double> limit = parse_limit(value);
      if (!limit) {
        error(line, value_column, std::string(key) + " '" + std::string(value) + "': expected a number ≥ 0");
        return;
      }
      for (const Bound& bound : expectation.bounds)
        if (bound.metric == *metric) error(line, key_column, std::string(key) + " bounded twice in one [expect]");
      expectation.bounds.push_back({*metric, *limit, line});
    } else if (key == "non-finite") {
      bool known = false;
      for (size_t i = 0; i < non_finite_rule_names.size(); ++i) {
        if (value == non_finite_rule_names[i]) {
          expectation.non_finite = static_cast<NonFiniteRule>(i);
          known = true;
        }
      }
      if (!known)
        error(line, value_column, "non-finite '" + std::string(value) + "': expected reference, forbid or match");
    } else if (key == "divergence") {
      expectation.divergence = std::string(value);
    } else if (key == "passes") {
      expect_passes(line, value, value_column, expectation);
    } else {
      error(line, key_column,
            "unknown key '" + std::string(key) +
                "' in [expect]; keys are max-abs, mean-abs, rmse, flip-mean, stored-max-abs, non-finite, divergence, "
                "passes");
    }
  }

  // `passes: TARGET COUNT, TARGET COUNT, …`
  void expect_passes(int line, std::string_view value, int value_column, Expectation& expectation) {
    expectation.passes_line = line;
    std::size_t at = 0;
    while (at <= value.size()) {
      std::size_t comma = value.find(',', at);
      if (comma == std::string_view::npos) comma = value.size();
      std::string_view entry = value.substr(at, comma - at);
      const std::size_t first = entry.find_first_not_of(' ');
      const int column = value_column + static_cast<int>(at + (first == std::string_view::npos ? 0 : first));
      std::istringstream words{std::string(entry)};
      std::string target, extra;
      long long count = -1;
      if (!(words >> target >> count) || (words >> extra) || count < 1 || count > 1000000) {
        error(line, column,
              "passes '" + std::string(trim(entry)) +
                  "': expected a target and a pass count ≥ 1, e.g. 'passes: gl12 12, combiners 10, glsl 1'");
      } else if (!select::find_target(target)) {
        error(line, column, "passes: unknown target '" + target + "'; targets are " + select::target_names_text());
      } else if (expectation.passes.count(target)) {
        error(line, column, "passes: target " + target + " counted twice in one [expect]");
      } else {
        expectation.passes[target] = static_cast<int>(count);
      }
      at = comma + 1;
    }
  }

  void finish() {
    int last = static_cast<int>(lines_.size()) + 1;
    if (!seen_test_) error(1, 1, "no [test] section (with at least 'purpose: ...')");
    if (seen_test_ && test_.purpose.empty()) error(1, 1, "[test] has no 'purpose:' line saying why this test exists");
    if (test_.surfaces.empty()) error(last, 1, "no [surface] section: a test renders at least one surface shader");
    for (Precision precision : all_precisions) {
      const auto& expectation = test_.expectations[static_cast<size_t>(precision)];
      if (!expectation) {
        error(last, 1,
              "no expectation for " + std::string(precision_name(precision)) + ": add [expect " +
                  std::string(precision_name(precision)) + "] (or [expect all]) with its bounds");
      } else if (expectation->bounds.empty() && !expectation->divergence) {
        error(expectation->line, 1,
              "[expect] for " + std::string(precision_name(precision)) +
                  " states no bound: give at least one metric bound or a divergence with its reason");
      }
    }
  }

  std::string path_;
  std::string_view text_;
  std::vector<std::string_view> lines_;
  TestFile test_;
  ReadFailure failure_;
  bool seen_test_ = false, seen_scene_ = false;
  std::string seen_keys_;
};

bool same_expectation(const Expectation& a, const Expectation& b) {
  if (a.non_finite != b.non_finite || a.divergence != b.divergence || a.bounds.size() != b.bounds.size() ||
      a.passes != b.passes)
    return false;
  for (size_t i = 0; i < a.bounds.size(); ++i)
    if (a.bounds[i].metric != b.bounds[i].metric || a.bounds[i].limit != b.bounds[i].limit) return false;
  return true;
}

void write_source(std::ostringstream& out, const std::string& source) {
  std::istringstream lines(source);
  std::string line;
  while (std::getline(lines, line)) {
    MPSHADE_ASSERT(line.empty() || line.front() != '[', "a shader source line starting with '[' would begin a section");
    out << line << "\n";
  }
}

}  // namespace

std::string_view metric_name(Metric metric) { return metric_names[static_cast<size_t>(metric)]; }

std::optional<Metric> parse_metric(std::string_view name) {
  for (size_t i = 0; i < metric_names.size(); ++i)
    if (metric_names[i] == name) return static_cast<Metric>(i);
  return std::nullopt;
}

std::string_view non_finite_rule_name(NonFiniteRule rule) { return non_finite_rule_names[static_cast<size_t>(rule)]; }

const Expectation& TestFile::expectation(Precision precision) const {
  const auto& expectation = expectations[static_cast<size_t>(precision)];
  MPSHADE_ASSERT(expectation.has_value(), "test file without an expectation for a precision");
  return *expectation;
}

std::string ReadFailure::render() const {
  std::string text;
  for (const std::string& line : errors) text += line + "\n";
  return text;
}

std::variant<TestFile, ReadFailure> parse_test_file(const std::string& path, std::string_view text) {
  return Reader(path, text).read();
}

std::variant<TestFile, ReadFailure> read_test_file(const std::string& path) {
  std::string text;
  if (std::optional<std::string> problem = read_input_file(path, text))
    return ReadFailure{{path + ": error: cannot read the test file: " + *problem}};
  return parse_test_file(path, text);
}

std::string format_test_file(const TestFile& test) {
  std::ostringstream out;
  out << "[test]\npurpose: " << test.purpose << "\ndialect: " << test.dialect << "\n";
  if (test.quick) out << "quick: yes\n";
  if (test.constant) out << "constant: " << *test.constant << "\n";
  out << "\n[scene]\nsize: " << test.size << "\ngeometry: " << test.geometry << "\n";
  for (const std::string& light : test.lights) out << "light: " << light << "\n";
  for (const std::string& parameter : test.parameters) out << "param: " << parameter << "\n";
  if (test.frame != 0) out << "frame: " << test.frame << "\n";
  for (const ShaderSection& surface : test.surfaces) {
    out << "\n[surface]\n";
    write_source(out, surface.source);
  }
  for (const ShaderSection& light : test.light_shaders) {
    out << "\n[light-shader";
    if (light.placement)
      out << " at " << shortest(light.placement->x) << "," << shortest(light.placement->y) << ","
          << shortest(light.placement->z);
    out << "]\n";
    write_source(out, light.source);
  }
  // Precisions with equal expectations share one section, in the order rgba8, fp16, fp32.
  std::array<bool, 3> written{};
  for (size_t i = 0; i < 3; ++i) {
    if (written[i] || !test.expectations[i]) continue;
    const Expectation& expectation = *test.expectations[i];
    out << "\n[expect";
    for (size_t j = i; j < 3; ++j) {
      if (!written[j] && test.expectations[j] && same_expectation(expectation, *test.expectations[j])) {
        out << " " << precision_name(all_precisions[j]);
        written[j] = true;
      }
    }
    out << "]\n";
    if (expectation.divergence) out << "divergence: " << *expectation.divergence << "\n";
    for (const Bound& bound : expectation.bounds)
      out << metric_name(bound.metric) << ": " << shortest(bound.limit) << "\n";
    if (expectation.non_finite != NonFiniteRule::reference)
      out << "non-finite: " << non_finite_rule_name(expectation.non_finite) << "\n";
    if (!expectation.passes.empty()) {
      out << "passes:";
      const char* separator = " ";
      for (const auto& [target, count] : expectation.passes) {
        out << separator << target << " " << count;
        separator = ", ";
      }
      out << "\n";
    }
  }
  return out.str();
}

scene::SceneRequest scene_request(const TestFile& test) {
  auto parsed = [](const auto& result) {
    MPSHADE_ASSERT(result.index() == 0, "a scene setting the reader accepted no longer parses");
    return std::get<0>(result);
  };
  scene::SceneRequest request;
  scene::Scene& scene = request.scene;
  scene::ImageSize size = parsed(scene::parse_image_size(test.size));
  scene.width = size.width;
  scene.height = size.height;
  scene::SceneObject object;
  object.geometry = parsed(scene::parse_geometry_setting(test.geometry));
  scene.camera = scene::default_camera_for(object.geometry);
  auto padded = [&](const ShaderSection& section) {
    return scene::ShaderSource{
        test.path, std::string(static_cast<size_t>(section.first_line - 1), '\n') + section.source, test.dialect};
  };
  for (const ShaderSection& surface : test.surfaces) object.surface_shaders.push_back(padded(surface));
  scene.objects.push_back(object);
  for (const std::string& light : test.lights) scene.lights.push_back(parsed(scene::parse_light_setting(light)));
  for (const std::string& parameter : test.parameters)
    scene.parameters.push_back(parsed(scene::parse_parameter_setting(parameter)));
  scene.frame = test.frame;
  for (const ShaderSection& light : test.light_shaders)
    request.light_shaders.push_back({padded(light), light.placement});
  return request;
}

bool is_test_file_path(std::string_view path) {
  constexpr std::string_view extension = ".shader_test";
  return path.size() > extension.size() && path.substr(path.size() - extension.size()) == extension;
}

}  // namespace mpshade::testfile
