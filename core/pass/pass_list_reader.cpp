// Reads pass-list files (see pass_list_reader.h): a cursor over one line at a time, one function per
// production of the writer's grammar (pass_text.cpp), then the cross-checks of each program.
#include "core/pass/pass_list_reader.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <sstream>

#include "core/support/input_file.h"

namespace mpshade::pass {

namespace {

// Thrown inside the reader only; read_pass_list turns it into a PassListError.
struct ParseError {
  std::size_t column;  // 0-based
  std::string message;
};

class Cursor {
 public:
  explicit Cursor(const std::string& text) : text_(text) {}

  std::size_t position() const { return position_; }
  bool at_end() const { return position_ >= text_.size(); }
  [[noreturn]] void fail(const std::string& message, std::optional<std::size_t> column = std::nullopt) const {
    throw ParseError{column.value_or(position_), message};
  }

  void skip_spaces() {
    while (position_ < text_.size() && text_[position_] == ' ') ++position_;
  }
  bool accept(std::string_view literal) {
    skip_spaces();
    if (text_.compare(position_, literal.size(), literal) != 0) return false;
    position_ += literal.size();
    return true;
  }
  void expect(std::string_view literal) {
    if (!accept(literal)) fail("expected '" + std::string(literal) + "'" + found());
  }
  // At least one space (the writer's separator), all of them consumed.
  void separator() {
    if (at_end() || text_[position_] != ' ') fail("expected a space" + found());
    skip_spaces();
  }
  void expect_end() {
    skip_spaces();
    if (!at_end()) fail("unexpected text at the end of the line" + found());
  }

  double number() {
    skip_spaces();
    const char* start = text_.c_str() + position_;
    char* end = nullptr;
    errno = 0;
    double value = std::strtod(start, &end);
    if (end == start) fail("expected a number" + found());
    // Values beyond binary64 are written as inf by the writer, so an overflowing decimal is hand-written.
    if (errno == ERANGE && std::abs(value) > 1) fail("number out of range");
    position_ += static_cast<std::size_t>(end - start);
    return value;
  }
  long long integer(long long limit = 1LL << 31) {
    skip_spaces();
    std::size_t start = position_;
    long long value = 0;
    while (position_ < text_.size() && text_[position_] >= '0' && text_[position_] <= '9') {
      value = value * 10 + (text_[position_++] - '0');
      if (value > limit) fail("number too large (at most " + std::to_string(limit) + ")", start);
    }
    if (position_ == start) fail("expected a non-negative whole number" + found());
    return value;
  }
  unsigned stencil_byte() {
    std::size_t start = (skip_spaces(), position_);
    expect("0x");
    unsigned value = 0;
    std::size_t digits = 0;
    while (position_ < text_.size() && std::isxdigit(static_cast<unsigned char>(text_[position_]))) {
      char c = static_cast<char>(std::tolower(static_cast<unsigned char>(text_[position_++])));
      value = value * 16 + static_cast<unsigned>(c <= '9' ? c - '0' : c - 'a' + 10);
      if (++digits > 2) fail("stencil values have 8 bits: at most 0xff", start);
    }
    if (digits == 0) fail("expected hexadecimal digits after 0x", start);
    return value;
  }
  std::string quoted() {
    expect("\"");
    std::size_t end = text_.find('"', position_);
    if (end == std::string::npos) fail("missing the closing '\"'");
    std::string value = text_.substr(position_, end - position_);
    position_ = end + 1;
    return value;
  }
  // The enumerator whose name (pass_text.h) is the next word; the longest match wins (lequal vs less).
  template <typename Enum, std::size_t N>
  Enum word(const Enum (&values)[N], std::string_view what) {
    skip_spaces();
    std::size_t end = position_;
    while (end < text_.size() && (std::isalpha(static_cast<unsigned char>(text_[end])) || text_[end] == '_')) ++end;
    std::string_view candidate(text_.data() + position_, end - position_);
    for (Enum value : values) {
      if (candidate == name(value)) {
        position_ = end;
        return value;
      }
    }
    std::string expected;
    for (Enum value : values) expected += (expected.empty() ? "" : ", ") + std::string(name(value));
    fail("expected " + std::string(what) + " (" + expected + ")" + found());
  }
  std::string rest() {
    std::string value = text_.substr(position_);
    position_ = text_.size();
    return value;
  }

 private:
  std::string found() const {
    if (at_end()) return ", found the end of the line";
    std::size_t end = text_.find(' ', position_);
    return ", found '" + text_.substr(position_, end == std::string::npos ? std::string::npos : end - position_) + "'";
  }

  const std::string& text_;
  std::size_t position_ = 0;
};

constexpr BlendEquation blend_equations[] = {BlendEquation::add, BlendEquation::subtract,
                                             BlendEquation::reverse_subtract, BlendEquation::min, BlendEquation::max};
constexpr BlendFactor blend_factors[] = {BlendFactor::zero,
                                         BlendFactor::one,
                                         BlendFactor::source_colour,
                                         BlendFactor::one_minus_source_colour,
                                         BlendFactor::destination_colour,
                                         BlendFactor::one_minus_destination_colour,
                                         BlendFactor::source_alpha,
                                         BlendFactor::one_minus_source_alpha,
                                         BlendFactor::destination_alpha,
                                         BlendFactor::one_minus_destination_alpha};
constexpr Comparison comparisons[] = {Comparison::never,     Comparison::less,    Comparison::less_equal,
                                      Comparison::equal,     Comparison::greater, Comparison::greater_equal,
                                      Comparison::not_equal, Comparison::always};
constexpr StencilOperation stencil_operations[] = {StencilOperation::keep,      StencilOperation::zero,
                                                   StencilOperation::replace,   StencilOperation::increment,
                                                   StencilOperation::decrement, StencilOperation::invert};

Colour colour(Cursor& in) {
  in.expect("(");
  Colour value{};
  for (double& channel : value) channel = in.number();
  in.expect(")");
  return value;
}

scene::Matrix4 matrix(Cursor& in) {
  if (in.accept("identity")) return scene::Matrix4::identity();
  in.expect("[");
  scene::Matrix4 value = scene::Matrix4::identity();
  for (int row = 0; row < 4; ++row) {
    if (row > 0) in.expect(";");
    for (int column = 0; column < 4; ++column) value[row][column] = in.number();
  }
  in.expect("]");
  return value;
}

PassState state(Cursor& in) {
  PassState s;
  in.expect("blend=");
  if (!in.accept("off")) {
    s.blend.enabled = true;
    s.blend.equation = in.word(blend_equations, "a blend equation");
    if (s.blend.equation != BlendEquation::min && s.blend.equation != BlendEquation::max) {
      in.expect("(");
      s.blend.source = in.word(blend_factors, "a blend factor");
      in.expect(",");
      s.blend.destination = in.word(blend_factors, "a blend factor");
      in.expect(")");
    }
  }
  in.expect("mask=");
  bool* channels[4] = {&s.mask.red, &s.mask.green, &s.mask.blue, &s.mask.alpha};
  const char letters[] = "rgba";
  for (std::size_t c = 0; c < 4; ++c) {
    if (in.accept(std::string_view(&letters[c], 1))) continue;
    if (!in.accept("-")) in.fail(std::string("expected '") + letters[c] + "' or '-' in the colour mask");
    *channels[c] = false;
  }
  in.expect("stencil=");
  if (!in.accept("off")) {
    s.stencil.enabled = true;
    s.stencil.comparison = in.word(comparisons, "a comparison");
    in.expect("(");
    in.expect("ref=");
    s.stencil.reference = in.stencil_byte();
    in.expect(",");
    in.expect("read=");
    s.stencil.read_mask = in.stencil_byte();
    in.expect(",");
    in.expect("write=");
    s.stencil.write_mask = in.stencil_byte();
    in.expect(";");
    s.stencil.on_stencil_fail = in.word(stencil_operations, "a stencil operation");
    in.expect(",");
    s.stencil.on_depth_fail = in.word(stencil_operations, "a stencil operation");
    in.expect(",");
    s.stencil.on_pass = in.word(stencil_operations, "a stencil operation");
    in.expect(")");
  }
  in.expect("alpha=");
  if (!in.accept("off")) {
    s.alpha_test.enabled = true;
    s.alpha_test.comparison = in.word(comparisons, "a comparison");
    in.expect("(");
    s.alpha_test.reference = in.number();
    in.expect(")");
  }
  in.expect("depth=");
  if (!in.accept("off")) {
    s.depth.enabled = true;
    s.depth.comparison = in.word(comparisons, "a comparison");
    s.depth.write = in.accept(",write");
  }
  return s;
}

SourceOrigin origin(Cursor& in) {
  in.expect("@");
  std::size_t start = in.position();
  std::string text = in.rest();
  if (text == "compiler") return {};
  std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    in.fail("expected '@compiler' or '@FILE:LINE'", start);
  SourceOrigin from{text.substr(0, colon), 0};
  for (std::size_t i = colon + 1; i < text.size(); ++i) {
    if (text[i] < '0' || text[i] > '9' || from.line > 100'000'000)
      in.fail("expected a line number after ':'", start + colon + 1);
    from.line = from.line * 10 + (text[i] - '0');
  }
  return from;
}

FragmentSource fragment_source(Cursor& in) {
  if (in.accept("constant(")) {
    ConstantColour c;
    in.skip_spaces();
    if (in.accept("parameter")) {
      c.parameter_slot = static_cast<int>(in.integer());
    } else {
      for (double& channel : c.value) channel = in.number();
    }
    in.expect(")");
    return c;
  }
  if (in.accept("texture(")) {
    TextureLookup t;
    t.texture = in.quoted();
    t.coordinate_matrix = matrix(in);
    if (in.accept("modulate")) t.modulate = colour(in);
    in.expect(")");
    return t;
  }
  if (in.accept("project(")) {
    ProjectiveLookup p;
    p.texture = in.quoted();
    p.projection_matrix = matrix(in);
    in.expect(")");
    return p;
  }
  if (in.accept("environment(")) {
    EnvironmentLookup e{in.quoted()};
    in.expect(")");
    return e;
  }
  if (in.accept("variable(")) {
    RestoreVariable r{static_cast<int>(in.integer())};
    in.expect(")");
    return r;
  }
  Lighting l;
  if (in.accept("ambient")) {
    l.term = LightingTerm::ambient;
  } else if (in.accept("diffuse")) {
    l.term = LightingTerm::diffuse;
  } else if (in.accept("specular(")) {
    l.term = LightingTerm::specular;
    l.specular_exponent = in.number();
    in.expect(")");
  } else {
    in.fail(
        "expected a fragment source (constant, texture, project, environment, variable, ambient, diffuse, "
        "specular)");
  }
  if (in.accept("lights=[")) {
    l.selection.lights.emplace();
    while (!in.accept("]")) l.selection.lights->push_back(static_cast<int>(in.integer()));
  }
  if (in.accept("light_colour")) l.selection.colour = colour(in);
  return l;
}

PixelOperation pixel_operation(Cursor& in) {
  if (in.accept("matrix(")) {
    ColourMatrix m;
    m.matrix = matrix(in);
    in.expect("bias");
    m.bias = colour(in);
    in.skip_spaces();
    if (in.accept("minus(parameter")) {
      m.bias_parameter_slot = static_cast<int>(in.integer());
      in.expect(")");
    }
    in.expect(")");
    return m;
  }
  if (in.accept("lookup(")) {
    in.expect("table");
    ChannelLookup l{static_cast<int>(in.integer())};
    in.expect(")");
    return l;
  }
  if (in.accept("dependent_read(")) {
    DependentRead d{in.quoted()};
    in.expect(")");
    return d;
  }
  if (in.accept("scale_bias(")) {
    ScaleBias s;
    in.expect("scale");
    s.scale = colour(in);
    in.expect("bias");
    s.bias = colour(in);
    in.expect(")");
    return s;
  }
  in.fail("expected a pixel operation (matrix, lookup, dependent_read, scale_bias)");
}

Pass pass_body(Cursor& in) {
  if (in.accept("geom ")) {
    GeomPass p;
    in.expect("cover=");
    if (in.accept("geometry")) {
      p.coverage = Coverage::object_geometry;
    } else if (in.accept("bbox")) {
      p.coverage = Coverage::bounding_box_under_stencil;
    } else {
      in.fail("expected 'geometry' or 'bbox'");
    }
    in.expect("source=");
    p.source = fragment_source(in);
    p.state = state(in);
    p.origin = origin(in);
    return p;
  }
  if (in.accept("copy ")) {
    CopyPass p;
    in.expect("op=");
    p.operation = pixel_operation(in);
    p.state = state(in);
    p.origin = origin(in);
    return p;
  }
  if (in.accept("copytex ")) {
    CopyTexturePass p;
    in.expect("variable=");
    p.texture_variable = static_cast<int>(in.integer());
    p.origin = origin(in);
    return p;
  }
  if (in.accept("query ")) {
    QueryPass p;
    p.state = state(in);
    in.expect("jump=");
    p.jump_to = static_cast<int>(in.integer());
    in.expect("max_iterations=");
    p.max_iterations = static_cast<int>(in.integer());
    p.origin = origin(in);
    return p;
  }
  if (in.accept("clear ")) {
    ClearPass p;
    in.expect("stencil=");
    p.stencil_bits = in.stencil_byte();
    p.origin = origin(in);
    return p;
  }
  in.fail("expected a pass kind (geom, copy, copytex, query, clear; target glsl's shader passes are not read)");
}

// What the header promises, checked against what follows when the program ends.
struct Header {
  int line = 0;
  long long passes = 0, tables = 0;
};

Header header(Cursor& in, PassProgram& program, int line) {
  Header h;
  h.line = line;
  in.expect("# mpshade passes:");
  h.passes = in.integer();
  in.expect("passes,");
  program.texture_variable_count = static_cast<int>(in.integer(4096));
  in.expect("texture variables,");
  h.tables = in.integer(4096);
  in.expect("lookup tables,");
  in.expect("stencil bits");
  program.stencil_bits_used = in.stencil_byte();
  program.clamp_fragment_colours = in.accept(", clamped");
  in.expect_end();
  return h;
}

// An index a pass names, checked against what the program has.
struct IndexCheck {
  int line;
  std::size_t column;
  long long value, count;
  const char* what;
};

struct ProgramInProgress {
  RunnableProgram runnable;
  Header header;
  std::vector<IndexCheck> checks;
};

void finish(ProgramInProgress& current, int last_line) {
  const PassProgram& program = current.runnable.program;
  auto fail_at = [](int line, std::size_t column, const std::string& message) {
    throw std::pair<int, ParseError>{line, ParseError{column, message}};
  };
  if (static_cast<long long>(program.passes.size()) != current.header.passes)
    fail_at(last_line, 0,
            "the header (line " + std::to_string(current.header.line) + ") announces " +
                std::to_string(current.header.passes) + " passes, the program has " +
                std::to_string(program.passes.size()));
  if (static_cast<long long>(program.lookup_tables.size()) != current.header.tables)
    fail_at(last_line, 0,
            "the header (line " + std::to_string(current.header.line) + ") announces " +
                std::to_string(current.header.tables) + " lookup tables, the program has " +
                std::to_string(program.lookup_tables.size()));
  for (const LookupTable& table : program.lookup_tables)
    if (table.entries[3].size() != static_cast<std::size_t>(table.size))
      fail_at(last_line, 0, "lookup table '" + table.function + "' lacks its entries (red, green, blue, alpha lines)");
  for (const IndexCheck& check : current.checks) {
    long long count = check.count;
    if (std::string_view(check.what) == "lookup table") count = static_cast<long long>(program.lookup_tables.size());
    if (std::string_view(check.what) == "hidden parameter")
      count = static_cast<long long>(current.runnable.hidden_parameters.size());
    if (check.value >= count)
      fail_at(check.line, check.column,
              std::string(check.what) + " " + std::to_string(check.value) + " does not exist (the program has " +
                  std::to_string(count) + ")");
  }
}

}  // namespace

std::variant<std::vector<RunnableProgram>, PassListError> read_pass_list(const std::string& text) {
  std::vector<RunnableProgram> programs;
  std::optional<ProgramInProgress> current;
  int line_number = 0;
  std::istringstream lines(text);
  std::string line;
  try {
    try {
      while (std::getline(lines, line)) {
        ++line_number;
        Cursor in(line);
        in.skip_spaces();
        if (in.at_end()) continue;
        if (line.rfind("# mpshade passes:", 0) == 0) {
          if (current) finish(*current, line_number - 1), programs.push_back(std::move(current->runnable));
          current.emplace();
          current->header = header(in, current->runnable.program, line_number);
          continue;
        }
        if (line[0] == '#') continue;  // a comment (hand-edited lists)
        if (!current) in.fail("expected the header '# mpshade passes: ...' before the program");
        PassProgram& program = current->runnable.program;
        static const char* const channel_names[] = {"red", "green", "blue", "alpha"};
        if (!program.lookup_tables.empty() && program.passes.empty() && current->runnable.hidden_parameters.empty()) {
          LookupTable& table = program.lookup_tables.back();
          std::size_t channel = 0;
          while (channel < 4 && !table.entries[channel].empty()) ++channel;
          if (channel < 4 && in.accept(std::string(channel_names[channel]) + " ")) {
            for (int i = 0; i < table.size; ++i) table.entries[channel].push_back(in.number());
            in.expect_end();
            continue;
          }
          if (channel < 4)
            in.fail("expected the " + std::string(channel_names[channel]) + " entries of table " +
                    std::to_string(program.lookup_tables.size() - 1) + " ('" + channel_names[channel] + "' and " +
                    std::to_string(table.size) + " numbers)");
        }
        if (in.accept("table ")) {
          if (!program.passes.empty() || !current->runnable.hidden_parameters.empty())
            in.fail("lookup tables come before the parameters and the passes", 0);
          std::size_t column = in.position();
          if (in.integer() != static_cast<long long>(program.lookup_tables.size()))
            in.fail(
                "expected table " + std::to_string(program.lookup_tables.size()) + " (tables are numbered in order)",
                column);
          in.expect("size=");
          column = in.position();
          LookupTable table;
          table.size = static_cast<int>(in.integer(1 << 20));
          if (table.size < 2) in.fail("a lookup table has at least 2 entries", column);
          if (!in.at_end()) {
            if (line[in.position()] != ' ') in.fail("expected a space before the table's description");
            // The description is the rest after exactly one space (it may itself start with spaces).
            table.function = line.substr(in.position() + 1);
          }
          program.lookup_tables.push_back(std::move(table));
          continue;
        }
        if (in.accept("parameter ")) {
          if (!program.passes.empty()) in.fail("parameters come before the passes", 0);
          std::size_t column = in.position();
          if (in.integer() != static_cast<long long>(current->runnable.hidden_parameters.size()))
            in.fail("expected parameter " + std::to_string(current->runnable.hidden_parameters.size()) +
                        " (parameters are numbered in order)",
                    column);
          current->runnable.hidden_parameters.push_back(colour(in));
          in.expect_end();
          continue;
        }
        std::size_t column = in.position();
        if (in.at_end() || line[column] < '0' || line[column] > '9') in.fail("expected a numbered pass");
        if (in.integer() != static_cast<long long>(program.passes.size()))
          in.fail("expected pass " + std::to_string(program.passes.size()) + " (passes are numbered in order)", column);
        in.separator();
        std::size_t body = in.position();
        Pass pass = pass_body(in);
        auto check = [&](long long value, long long count, const char* what) {
          current->checks.push_back({line_number, body, value, count, what});
        };
        const int index = static_cast<int>(program.passes.size());
        if (const auto* geom = std::get_if<GeomPass>(&pass)) {
          if (const auto* c = std::get_if<ConstantColour>(&geom->source); c && c->parameter_slot >= 0)
            check(c->parameter_slot, 0, "hidden parameter");
          if (const auto* r = std::get_if<RestoreVariable>(&geom->source))
            check(r->texture_variable, program.texture_variable_count, "texture variable");
        } else if (const auto* copy = std::get_if<CopyPass>(&pass)) {
          if (const auto* m = std::get_if<ColourMatrix>(&copy->operation); m && m->bias_parameter_slot >= 0)
            check(m->bias_parameter_slot, 0, "hidden parameter");
          if (const auto* l = std::get_if<ChannelLookup>(&copy->operation)) check(l->table, 0, "lookup table");
        } else if (const auto* save = std::get_if<CopyTexturePass>(&pass)) {
          check(save->texture_variable, program.texture_variable_count, "texture variable");
        } else if (const auto* query = std::get_if<QueryPass>(&pass)) {
          if (query->jump_to > index) in.fail("a query jumps back: jump= must be at most its own index", body);
        }
        program.passes.push_back(std::move(pass));
      }
      if (!current) throw ParseError{0, "no pass program: expected the header '# mpshade passes: ...'"};
      finish(*current, line_number);
      programs.push_back(std::move(current->runnable));
    } catch (const ParseError& error) {
      throw std::pair<int, ParseError>{std::max(line_number, 1), error};
    }
  } catch (const std::pair<int, ParseError>& located) {
    return PassListError{located.first, static_cast<int>(located.second.column) + 1, located.second.message};
  }
  return programs;
}

std::variant<std::vector<RunnableProgram>, std::string> read_pass_list_file(const std::string& path) {
  std::string text;  // a regular file under the input size limit only (core/support/input_file.h)
  if (std::optional<std::string> unreadable = read_input_file(path, text))
    return path + ": error: cannot read the pass list: " + *unreadable;
  auto read = read_pass_list(text);
  if (auto* error = std::get_if<PassListError>(&read))
    return path + ":" + std::to_string(error->line) + ":" + std::to_string(error->column) +
           ": error: " + error->message;
  return std::move(std::get<std::vector<RunnableProgram>>(read));
}

}  // namespace mpshade::pass
