// Reads pass-list files (see pass_list_reader.h): a cursor over one line at a time, one function per
// production of the writer's grammar (pass_text.cpp), the lines that continue a shader or stages pass (its
// nodes and statements, its units), then the cross-checks of each program.
#include "core/pass/pass_list_reader.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <sstream>

#include "core/support/input_file.h"

namespace mpshade::pass {

namespace {

// What a list may ask for, each a limit of ours far above what the compiler makes, so that a hand-written list
// cannot make the executor, the pass simulator or the GLSL compiler run out of stack, memory or time.
constexpr long long max_loop_iterations = 1'000'000;  // a query pass's; a fragment program's loop bodies, in all
constexpr long long max_registers = 4096;
constexpr long long max_nodes = 65536;
constexpr int max_tree_depth = 4096;             // the executor's and the simulator's walks of a tree recurse
constexpr std::size_t max_relation_parts = 256;  // each part nests one parenthesis deeper in the GLSL
constexpr std::size_t max_stages = 8;            // texture units: Mesa's GL_MAX_TEXTURE_UNITS

// Thrown inside the reader only; read_pass_list turns it into a PassListError.
struct ParseError {
  std::size_t column;  // 0-based
  std::string message;
};
// An error on another line than the one being read (a check made when a pass or a program ends).
struct LocatedError {
  int line;
  ParseError error;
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
  // The next non-space character (0 at the end), nothing consumed but the spaces.
  char peek() {
    skip_spaces();
    return at_end() ? '\0' : text_[position_];
  }
  // The word that follows: a letter, then letters, digits and underscores (nothing consumed but the spaces).
  std::string_view next_word() {
    skip_spaces();
    std::size_t end = position_;
    while (end < text_.size() &&
           (std::isalpha(static_cast<unsigned char>(text_[end])) ||
            (end > position_ && std::isdigit(static_cast<unsigned char>(text_[end]))) || text_[end] == '_'))
      ++end;
    return std::string_view(text_.data() + position_, end - position_);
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
  // A name in double quotes, with the writer's escapes (\", \\, \n) undone.
  std::string quoted() {
    expect("\"");
    std::string value;
    while (position_ < text_.size() && text_[position_] != '"') {
      char c = text_[position_++];
      if (c == '\\') {
        if (position_ >= text_.size()) break;
        char escaped = text_[position_++];
        if (escaped != '"' && escaped != '\\' && escaped != 'n')
          fail("unknown escape '\\" + std::string(1, escaped) + "' (the names escape \\\", \\\\ and \\n)",
               position_ - 2);
        c = escaped == 'n' ? '\n' : escaped;
      }
      value += c;
    }
    if (at_end()) fail("missing the closing '\"'");
    ++position_;
    return value;
  }
  // The enumerator whose name (pass_text.h) is the next word; the longest match wins (lequal vs less).
  template <typename Enum, std::size_t N>
  Enum word(const Enum (&values)[N], std::string_view what) {
    std::string_view candidate = next_word();
    for (Enum value : values) {
      if (candidate == name(value)) {
        position_ += candidate.size();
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
  std::string found() const {
    if (at_end()) return ", found the end of the line";
    std::size_t end = text_.find(' ', position_);
    return ", found '" + text_.substr(position_, end == std::string::npos ? std::string::npos : end - position_) + "'";
  }

 private:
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
// Every operation a node line names (a source node is its source's own text).
constexpr FragmentOperation node_operations[] = {
    FragmentOperation::framebuffer,   FragmentOperation::variable,   FragmentOperation::add,
    FragmentOperation::subtract,      FragmentOperation::multiply,   FragmentOperation::minimum,
    FragmentOperation::maximum,       FragmentOperation::blend,      FragmentOperation::over,
    FragmentOperation::under,         FragmentOperation::masked,     FragmentOperation::lookup,
    FragmentOperation::transform,     FragmentOperation::scale_bias, FragmentOperation::clamp,
    FragmentOperation::dependent_read};
constexpr CombineFunction combine_functions[] = {
    CombineFunction::replace,     CombineFunction::modulate, CombineFunction::add,      CombineFunction::add_signed,
    CombineFunction::interpolate, CombineFunction::subtract, CombineFunction::dot3_rgb, CombineFunction::dot3_rgba};
constexpr CombineSource combine_sources[] = {CombineSource::texture, CombineSource::constant,
                                             CombineSource::primary_colour, CombineSource::previous};
constexpr std::string_view source_words[] = {"constant", "texture", "project", "environment",
                                             "variable", "ambient", "diffuse", "specular"};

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

// Where the parts of a pass state begin on the line, for the checks a pass makes of them.
struct StateColumns {
  std::size_t stencil = 0, depth = 0;
};

PassState state(Cursor& in, StateColumns* columns = nullptr) {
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
  if (columns) columns->stencil = (in.skip_spaces(), in.position());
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
  if (columns) columns->depth = (in.skip_spaces(), in.position());
  in.expect("depth=");
  if (!in.accept("off")) {
    s.depth.enabled = true;
    s.depth.comparison = in.word(comparisons, "a comparison");
    s.depth.write = in.accept(",write");
  }
  return s;
}

// What the executor and the pass simulator assume of a pass's depth test, as every pass the compiler makes has
// it: a pass drawing the object's triangles tests depth EQUAL against the pre-pass without writing it and keeps
// the stencil where that test fails; a pass drawing the bounding box or copying the framebuffer tests no depth.
void check_depth(const Cursor& in, const PassState& s, const StateColumns& columns, bool draws_triangles) {
  if (!draws_triangles) {
    if (s.depth.enabled)
      in.fail("this pass covers the bounding box (or copies the framebuffer): depth=off", columns.depth);
    return;
  }
  if (!s.depth.enabled || s.depth.comparison != Comparison::equal || s.depth.write)
    in.fail("a pass drawing the object's triangles tests depth=equal against the depth pre-pass, without write",
            columns.depth);
  if (s.stencil.enabled && s.stencil.on_depth_fail != StencilOperation::keep)
    in.fail(
        "a pass drawing the object's triangles keeps the stencil where the depth test fails "
        "(stencil=…;FAIL,keep,PASS)",
        columns.stencil);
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

Coverage coverage(Cursor& in) {
  in.expect("cover=");
  if (in.accept("geometry")) return Coverage::object_geometry;
  if (in.accept("bbox")) return Coverage::bounding_box_under_stencil;
  in.fail("expected 'geometry' or 'bbox'" + in.found());
}

// An index a pass names, checked against what the program has when it ends (tables and parameters are counted
// then), or at once against a count already known.
struct IndexCheck {
  int line;
  std::size_t column;
  long long value, count;
  const char* what;
};

// A statement block of a shader pass still open: an if (its then or else branch) or a loop.
struct OpenBlock {
  std::variant<FragmentIf, FragmentLoop> statement;
  bool in_else = false;
  int line = 0;
  long long iterations = 1;  // the times a fragment may run its body: the product of the loops around it
};
// The shader or stages pass whose lines are being read (a shader: its nodes, then its statements).
struct OpenPass {
  int line = 0;
  long long nodes = 0;  // a shader's announced nodes
  std::vector<OpenBlock> blocks;
  std::vector<int> visited;  // per node: the assignment whose tree last reached it (the tree check)
  int assignments = 0;
  long long loop_body_runs = 0;  // the most times a fragment may run loop bodies, over every loop so far
};
// A program from its header to its end.
struct ProgramInProgress {
  RunnableProgram runnable;
  int header_line = 0;
  long long passes = 0, tables = 0;  // as the header announces
  std::vector<IndexCheck> checks;
  std::optional<OpenPass> open;
};

// Reads one list: the lines in order, each program's state kept until its end.
class ListReader {
 public:
  std::vector<RunnableProgram> read(const std::string& text) {
    std::istringstream lines(text);
    std::string line;
    try {
      while (std::getline(lines, line)) {
        ++line_number_;
        Cursor in(line);
        read_line(in, line);
      }
      if (!current_) throw ParseError{0, "no pass program: expected the header '# mpshade passes: ...'"};
      end_program(line_number_);
    } catch (const ParseError& error) {
      throw LocatedError{std::max(line_number_, 1), error};
    }
    return std::move(programs_);
  }

 private:
  void read_line(Cursor& in, const std::string& line) {
    in.skip_spaces();
    if (in.at_end()) return;
    if (line.rfind("# mpshade passes:", 0) == 0) {
      if (current_) end_program(line_number_ - 1);
      current_.emplace();
      header(in);
      return;
    }
    if (line[0] == '#') return;  // a comment (hand-edited lists)
    if (!current_) in.fail("expected the header '# mpshade passes: ...' before the program");
    // A shader or stages pass goes on until the next numbered pass (or the header of the next program).
    if (current_->open && !std::isdigit(static_cast<unsigned char>(in.peek()))) {
      continue_open_pass(in);
      return;
    }
    close_open_pass();
    PassProgram& program = current_->runnable.program;
    std::vector<Colour>& parameters = current_->runnable.hidden_parameters;
    static const char* const channel_names[] = {"red", "green", "blue", "alpha"};
    if (!program.lookup_tables.empty() && program.passes.empty() && parameters.empty()) {
      LookupTable& table = program.lookup_tables.back();
      std::size_t channel = 0;
      while (channel < 4 && !table.entries[channel].empty()) ++channel;
      if (channel < 4 && in.accept(std::string(channel_names[channel]) + " ")) {
        for (int i = 0; i < table.size; ++i) table.entries[channel].push_back(in.number());
        in.expect_end();
        return;
      }
      if (channel < 4)
        in.fail("expected the " + std::string(channel_names[channel]) + " entries of table " +
                std::to_string(program.lookup_tables.size() - 1) + " ('" + channel_names[channel] + "' and " +
                std::to_string(table.size) + " numbers)");
    }
    if (in.accept("table ")) {
      if (!program.passes.empty() || !parameters.empty())
        in.fail("lookup tables come before the parameters and the passes", 0);
      std::size_t column = in.position();
      if (in.integer() != static_cast<long long>(program.lookup_tables.size()))
        in.fail("expected table " + std::to_string(program.lookup_tables.size()) + " (tables are numbered in order)",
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
      return;
    }
    if (in.accept("parameter ")) {
      if (!program.passes.empty()) in.fail("parameters come before the passes", 0);
      std::size_t column = in.position();
      if (in.integer() != static_cast<long long>(parameters.size()))
        in.fail("expected parameter " + std::to_string(parameters.size()) + " (parameters are numbered in order)",
                column);
      parameters.push_back(colour(in));
      in.expect_end();
      return;
    }
    std::size_t column = in.position();
    if (in.at_end() || line[column] < '0' || line[column] > '9') in.fail("expected a numbered pass");
    if (in.integer() != static_cast<long long>(program.passes.size()))
      in.fail("expected pass " + std::to_string(program.passes.size()) + " (passes are numbered in order)", column);
    in.separator();
    pass_line(in);
  }

  void header(Cursor& in) {
    ProgramInProgress& p = *current_;
    PassProgram& program = p.runnable.program;
    p.header_line = line_number_;
    in.expect("# mpshade passes:");
    p.passes = in.integer();
    in.expect("passes,");
    program.texture_variable_count = static_cast<int>(in.integer(4096));
    in.expect("texture variables,");
    p.tables = in.integer(4096);
    in.expect("lookup tables,");
    in.expect("stencil bits");
    program.stencil_bits_used = in.stencil_byte();
    program.clamp_fragment_colours = in.accept(", clamped");
    program.tables_in_binary32 = in.accept(", binary32 tables");
    in.expect_end();
  }

  // Checks `value` < `count` now, or when the program ends for the counts known only then (tables, parameters).
  void check(long long value, long long count, const char* what, std::size_t column) {
    current_->checks.push_back({line_number_, column, value, count, what});
  }
  // Checks `value` < `count` at once (`owner`: the program, or the shader pass whose registers and nodes count).
  void check_now(const Cursor& in, long long value, long long count, const std::string& what, std::size_t column,
                 const char* owner = "the program") {
    if (value >= count)
      in.fail(what + " " + std::to_string(value) + " does not exist (" + owner + " has " + std::to_string(count) + ")",
              column);
  }

  ConstantColour constant_colour(Cursor& in) {
    in.expect("constant(");
    ConstantColour c;
    if (in.accept("parameter")) {
      std::size_t column = (in.skip_spaces(), in.position());
      c.parameter_slot = static_cast<int>(in.integer());
      check(c.parameter_slot, 0, "hidden parameter", column);
    } else {
      for (double& channel : c.value) channel = in.number();
    }
    in.expect(")");
    return c;
  }

  RestoreVariable restore_variable(Cursor& in) {
    in.expect("variable(");
    std::size_t column = (in.skip_spaces(), in.position());
    RestoreVariable r{static_cast<int>(in.integer())};
    check_now(in, r.texture_variable, current_->runnable.program.texture_variable_count, "texture variable", column);
    in.expect(")");
    return r;
  }

  TextureLookup texture_lookup(Cursor& in) {
    in.expect("texture(");
    TextureLookup t;
    t.texture = in.quoted();
    t.coordinate_matrix = matrix(in);
    if (in.accept("modulate")) t.modulate = colour(in);
    in.expect(")");
    return t;
  }

  ProjectiveLookup projective_lookup(Cursor& in) {
    in.expect("project(");
    ProjectiveLookup p;
    p.texture = in.quoted();
    p.projection_matrix = matrix(in);
    in.expect(")");
    return p;
  }

  FragmentSource fragment_source(Cursor& in) {
    const std::string_view word = in.next_word();
    if (word == "constant") return constant_colour(in);
    if (word == "texture") return texture_lookup(in);
    if (word == "project") return projective_lookup(in);
    if (word == "variable") return restore_variable(in);
    if (in.accept("environment(")) {
      EnvironmentLookup e{in.quoted()};
      in.expect(")");
      return e;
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
          "specular)" +
          in.found());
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
        std::size_t column = (in.skip_spaces(), in.position());
        m.bias_parameter_slot = static_cast<int>(in.integer());
        check(m.bias_parameter_slot, 0, "hidden parameter", column);
        in.expect(")");
      }
      in.expect(")");
      return m;
    }
    if (in.accept("lookup(")) {
      in.expect("table");
      std::size_t column = (in.skip_spaces(), in.position());
      ChannelLookup l{static_cast<int>(in.integer())};
      check(l.table, 0, "lookup table", column);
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
    in.fail("expected a pixel operation (matrix, lookup, dependent_read, scale_bias)" + in.found());
  }

  // The state, the depth test the pass's cover needs, and the origin: how the line of every drawing pass ends.
  template <typename DrawingPass>
  static void state_and_origin(Cursor& in, DrawingPass& p, bool draws_triangles) {
    StateColumns columns;
    p.state = state(in, &columns);
    check_depth(in, p.state, columns, draws_triangles);
    p.origin = origin(in);
  }

  void pass_line(Cursor& in) {
    PassProgram& program = current_->runnable.program;
    const int index = static_cast<int>(program.passes.size());
    if (in.accept("geom ")) {
      GeomPass p;
      p.coverage = coverage(in);
      in.expect("source=");
      std::size_t source_column = (in.skip_spaces(), in.position());
      p.source = fragment_source(in);
      const bool triangles = p.coverage == Coverage::object_geometry;
      if (!triangles && !std::holds_alternative<ConstantColour>(p.source) &&
          !std::holds_alternative<RestoreVariable>(p.source))
        in.fail(
            "a bounding-box pass draws no triangles to read a texture or light at: its source is a constant or "
            "a variable",
            source_column);
      state_and_origin(in, p, triangles);
      program.passes.emplace_back(std::move(p));
    } else if (in.accept("copy ")) {
      CopyPass p;
      in.expect("op=");
      p.operation = pixel_operation(in);
      state_and_origin(in, p, false);
      program.passes.emplace_back(std::move(p));
    } else if (in.accept("copytex ")) {
      CopyTexturePass p;
      in.expect("variable=");
      std::size_t column = (in.skip_spaces(), in.position());
      p.texture_variable = static_cast<int>(in.integer());
      check_now(in, p.texture_variable, program.texture_variable_count, "texture variable", column);
      p.origin = origin(in);
      program.passes.emplace_back(std::move(p));
    } else if (in.accept("query ")) {
      QueryPass p;
      std::size_t body = in.position();
      p.state = state(in);
      in.expect("jump=");
      p.jump_to = static_cast<int>(in.integer());
      if (p.jump_to > index) in.fail("a query jumps back: jump= must be at most its own index", body);
      in.expect("max_iterations=");
      p.max_iterations = static_cast<int>(in.integer(max_loop_iterations));
      p.origin = origin(in);
      program.passes.emplace_back(std::move(p));
    } else if (in.accept("clear ")) {
      ClearPass p;
      in.expect("stencil=");
      p.stencil_bits = in.stencil_byte();
      p.origin = origin(in);
      program.passes.emplace_back(std::move(p));
    } else if (in.accept("stages ")) {
      CombinerPass p;
      p.coverage = coverage(in);
      in.expect("primary=");
      p.primary_colour = constant_colour(in);
      state_and_origin(in, p, p.coverage == Coverage::object_geometry);
      program.passes.emplace_back(std::move(p));
      current_->open = OpenPass{line_number_, 0, {}, {}, 0};
    } else if (in.accept("shader ")) {
      ShaderPass p;
      in.expect("nodes=");
      const long long nodes = in.integer(max_nodes);
      in.expect("registers=");
      p.program.registers = static_cast<int>(in.integer(max_registers));
      p.program.nodes.reserve(static_cast<std::size_t>(nodes));
      state_and_origin(in, p, true);
      program.passes.emplace_back(std::move(p));
      current_->open = OpenPass{line_number_, nodes, {}, std::vector<int>(static_cast<std::size_t>(nodes), -1), 0};
    } else {
      in.fail("expected a pass kind (geom, copy, copytex, query, clear, stages, shader)" + in.found());
    }
  }

  // ---- The lines of a stages pass: `unit K: FUNCTION(ARGUMENTS) [scale=R,A] [constant=…] texture=…` ----

  CombineArgument combine_argument(Cursor& in) {
    CombineArgument argument;
    const bool inverted = in.accept("1-");
    argument.source = in.word(combine_sources, "a stage argument");
    const bool alpha = in.accept(".a");
    argument.operand = inverted ? (alpha ? CombineOperand::one_minus_alpha : CombineOperand::one_minus_colour)
                                : (alpha ? CombineOperand::alpha : CombineOperand::colour);
    return argument;
  }

  void unit_line(Cursor& in, CombinerPass& pass) {
    in.expect("unit");
    std::size_t column = (in.skip_spaces(), in.position());
    const long long unit = in.integer();
    if (unit != static_cast<long long>(pass.stages.size()))
      in.fail("expected unit " + std::to_string(pass.stages.size()) + " (units are numbered in order)", column);
    if (pass.stages.size() >= max_stages)
      in.fail("a stages pass chains at most " + std::to_string(max_stages) +
                  " stages, one a texture unit (Mesa's GL_MAX_TEXTURE_UNITS)",
              column);
    in.expect(":");
    CombinerStage stage;
    stage.function = in.word(combine_functions, "a texture-environment function");
    in.expect("(");
    bool reads_constant = false;
    const int count = argument_count(stage.function);
    for (int k = 0; k < count; ++k) {
      if (k > 0 && !in.accept(","))
        in.fail(std::string(name(stage.function)) + " takes " + std::to_string(count) + " arguments" + in.found());
      stage.arguments[static_cast<std::size_t>(k)] = combine_argument(in);
      reads_constant |= stage.arguments[static_cast<std::size_t>(k)].source == CombineSource::constant;
    }
    if (!in.accept(")"))
      in.fail(std::string(name(stage.function)) + " takes " + std::to_string(count) + " arguments" + in.found());
    if (in.accept("scale=")) {
      for (int* scale : {&stage.rgb_scale, &stage.alpha_scale}) {
        if (scale == &stage.alpha_scale) in.expect(",");
        column = (in.skip_spaces(), in.position());
        *scale = static_cast<int>(in.integer(4));
        if (*scale != 1 && *scale != 2 && *scale != 4) in.fail("a stage's scale is 1, 2 or 4", column);
      }
    }
    column = (in.skip_spaces(), in.position());
    if (in.accept("constant=")) {
      if (!reads_constant) in.fail("constant= is given, but no argument of the stage reads the constant", column);
      stage.constant = constant_colour(in);
    } else if (reads_constant) {
      in.fail("an argument reads the constant: the stage gives constant=constant(…) before texture=", column);
    }
    in.expect("texture=");
    column = (in.skip_spaces(), in.position());
    const bool triangles = pass.coverage == Coverage::object_geometry;
    const std::string_view word = in.next_word();
    if (in.accept("none")) {
      stage.texture = std::monostate{};
    } else if (word == "variable") {
      stage.texture = restore_variable(in);
    } else if (word == "texture" || word == "project") {
      if (!triangles)
        in.fail("a bounding-box pass has no texture coordinates: its stages read a variable or none", column);
      if (word == "project") {
        stage.texture = projective_lookup(in);
      } else {
        TextureLookup lookup = texture_lookup(in);
        if (lookup.modulate != Colour{1, 1, 1, 1})
          in.fail("a stage's texture has no modulate colour (a stage modulates with an argument)", column);
        stage.texture = std::move(lookup);
      }
    } else {
      in.fail("expected a stage's texture (none, texture, project, variable)" + in.found());
    }
    in.expect_end();
    pass.stages.push_back(std::move(stage));
  }

  // ---- The lines of a shader pass: its nodes `nK = …`, then its statements ----

  void node_line(Cursor& in, ShaderPass& pass) {
    FragmentProgram& program = pass.program;
    const int k = static_cast<int>(program.nodes.size());
    in.expect("n");
    std::size_t column = in.position();
    if (in.integer() != k) in.fail("expected node n" + std::to_string(k) + " (nodes are numbered in order)", column);
    in.expect("=");
    FragmentNode node;
    const std::string_view word = in.next_word();
    if (std::find(std::begin(source_words), std::end(source_words), word) != std::end(source_words)) {
      node.operation = FragmentOperation::source;
      node.source = fragment_source(in);
      in.expect_end();
      program.nodes.push_back(std::move(node));
      return;
    }
    const bool known = std::any_of(std::begin(node_operations), std::end(node_operations),
                                   [&](FragmentOperation operation) { return word == name(operation); });
    if (!known)
      in.fail(
          "expected an operation (framebuffer, register, add, subtract, multiply, min, max, blend, over, under, "
          "masked, lookup, transform, scale_bias, clamp, dependent_read) or a fragment source (constant, "
          "texture, project, environment, variable, ambient, diffuse, specular)" +
          in.found());
    node.operation = in.word(node_operations, "an operation");
    if (node.operation == FragmentOperation::variable) {
      in.expect("(");
      column = (in.skip_spaces(), in.position());
      node.index = static_cast<int>(in.integer());
      check_now(in, node.index, program.registers, "register", column, "the shader pass");
      in.expect(")");
    } else if (node.operation != FragmentOperation::framebuffer) {
      in.expect("(");
      for (int operand = 0; operand < operand_count(node.operation); ++operand) {
        if (operand > 0 && !in.accept(","))
          in.fail(std::string(name(node.operation)) + " takes two operands" + in.found());
        in.expect("n");
        column = in.position();
        const long long value = in.integer();
        if (value >= k)
          in.fail("operand n" + std::to_string(value) + " of n" + std::to_string(k) +
                      " is not an earlier node (a node's operands come before it)",
                  column - 1);
        node.operands[static_cast<std::size_t>(operand)] = static_cast<int>(value);
      }
      switch (node.operation) {
        case FragmentOperation::masked: {
          in.expect("mask=");
          column = (in.skip_spaces(), in.position());
          node.mask = in.stencil_byte();
          if (node.mask > 0xf) in.fail("a channel mask has 4 bits (red 0x1 … alpha 0x8): at most 0x0f", column);
          break;
        }
        case FragmentOperation::lookup:
          in.expect("table");
          column = (in.skip_spaces(), in.position());
          node.index = static_cast<int>(in.integer());
          check(node.index, 0, "lookup table", column);
          break;
        case FragmentOperation::transform:
          node.matrix = matrix(in);
          in.expect("bias");
          node.bias = colour(in);
          break;
        case FragmentOperation::scale_bias:
          in.expect("scale");
          node.colour = colour(in);
          in.expect("bias");
          node.bias = colour(in);
          break;
        case FragmentOperation::dependent_read: node.texture = in.quoted(); break;
        default: break;
      }
      in.expect(")");
    }
    in.expect_end();
    program.nodes.push_back(std::move(node));
  }

  FragmentComparison comparison(Cursor& in) {
    FragmentComparison c;
    in.expect("FB[");
    const char* const channels = "rgba";
    const char letter = in.peek();
    const char* found = letter != '\0' ? std::strchr(channels, letter) : nullptr;
    if (!found) in.fail("expected a channel (r, g, b or a)" + in.found());
    c.channel = static_cast<int>(found - channels);
    in.expect(std::string_view(found, 1));
    in.expect("]");
    c.comparison = in.word(comparisons, "a comparison");
    if (in.accept("parameter")) {
      std::size_t column = (in.skip_spaces(), in.position());
      c.parameter_slot = static_cast<int>(in.integer());
      check(c.parameter_slot, 0, "hidden parameter", column);
    } else {
      c.value = in.number();
    }
    return c;
  }

  FragmentRelation relation(Cursor& in) {
    FragmentRelation r;
    r.first = comparison(in);
    for (;;) {
      std::size_t column = (in.skip_spaces(), in.position());
      bool all_of = true;
      if (in.accept("&&")) {
        all_of = true;
      } else if (in.accept("||")) {
        all_of = false;
      } else {
        return r;
      }
      if (r.combined.size() + 1 >= max_relation_parts)
        in.fail("a relation combines at most " + std::to_string(max_relation_parts) + " comparisons", column);
      r.combined.emplace_back(all_of, comparison(in));
    }
  }

  // The tree of node `root` reaches no node twice (the executor declares each node of a tree once, and the
  // simulator evaluates a shared node once per use) and is at most max_tree_depth deep.
  void check_tree(const Cursor& in, OpenPass& open, const FragmentProgram& program, int root, std::size_t column) {
    const int stamp = open.assignments++;
    std::vector<std::pair<int, int>> pending{{root, 1}};  // node, depth
    while (!pending.empty()) {
      auto [k, depth] = pending.back();
      pending.pop_back();
      if (depth > max_tree_depth)
        in.fail(
            "the tree of n" + std::to_string(root) + " is more than " + std::to_string(max_tree_depth) + " nodes deep",
            column);
      int& seen = open.visited[static_cast<std::size_t>(k)];
      if (seen == stamp)
        in.fail("node n" + std::to_string(k) + " is used twice in the tree of n" + std::to_string(root) +
                    " (the trees of a fragment program share no node: give it twice)",
                column);
      seen = stamp;
      for (int operand : program.nodes[static_cast<std::size_t>(k)].operands)
        if (operand >= 0) pending.emplace_back(operand, depth + 1);
    }
  }

  std::vector<FragmentStatement>& innermost(ShaderPass& pass, OpenPass& open) {
    if (open.blocks.empty()) return pass.program.body;
    OpenBlock& block = open.blocks.back();
    if (auto* branch = std::get_if<FragmentIf>(&block.statement))
      return block.in_else ? branch->else_branch : branch->then_branch;
    return std::get<FragmentLoop>(block.statement).body;
  }

  void statement_line(Cursor& in, ShaderPass& pass, OpenPass& open) {
    FragmentProgram& program = pass.program;
    const std::size_t start = in.position();
    if (in.accept("}")) {
      if (open.blocks.empty()) in.fail("'}' closes no if or while", start);
      if (in.accept("else")) {
        auto* branch = std::get_if<FragmentIf>(&open.blocks.back().statement);
        if (!branch || open.blocks.back().in_else)
          in.fail("'} else {' follows the statements of an if's first branch only", start);
        in.expect("{");
        in.expect_end();
        open.blocks.back().in_else = true;
        return;
      }
      in.expect_end();
      OpenBlock closed = std::move(open.blocks.back());
      open.blocks.pop_back();
      std::visit([&](auto& statement) { innermost(pass, open).emplace_back(std::move(statement)); }, closed.statement);
      return;
    }
    if (in.accept("FB")) {
      in.expect("=");
      in.expect("n");
      std::size_t column = in.position();
      const long long node = in.integer();
      if (node >= static_cast<long long>(program.nodes.size()))
        in.fail("node n" + std::to_string(node) + " does not exist (the shader pass has " +
                    std::to_string(program.nodes.size()) + " nodes)",
                column - 1);
      check_tree(in, open, program, static_cast<int>(node), column - 1);
      FragmentAssign assign{static_cast<int>(node), origin(in)};
      innermost(pass, open).emplace_back(std::move(assign));
      return;
    }
    if (in.accept("register(")) {
      std::size_t column = (in.skip_spaces(), in.position());
      const long long variable = in.integer();
      check_now(in, variable, program.registers, "register", column, "the shader pass");
      in.expect(")");
      in.expect("=");
      in.expect("FB");
      FragmentSave save{static_cast<int>(variable), origin(in)};
      innermost(pass, open).emplace_back(std::move(save));
      return;
    }
    const bool is_if = in.accept("if ");
    if (is_if || in.accept("while ")) {
      if (open.blocks.size() >= static_cast<std::size_t>(max_fragment_nesting))
        in.fail("ifs and whiles nest at most " + std::to_string(max_fragment_nesting) + " deep in a fragment program",
                start);
      OpenBlock block;
      block.line = line_number_;
      block.iterations = open.blocks.empty() ? 1 : open.blocks.back().iterations;
      FragmentRelation r = relation(in);
      if (is_if) {
        in.expect("{");
        block.statement = FragmentIf{std::move(r), {}, {}, origin(in)};
      } else {
        in.expect("max_iterations=");
        std::size_t column = (in.skip_spaces(), in.position());
        const long long iterations = in.integer(max_loop_iterations);
        // A fragment runs this body up to the product of the loops around it times, and all the program's
        // bodies up to the sum of those: bounded, so that no list keeps llvmpipe in one draw for hours.
        block.iterations *= std::max(1LL, iterations);
        open.loop_body_runs += block.iterations;
        if (open.loop_body_runs > max_loop_iterations)
          in.fail("with the loops around it, this loop's body may run " + std::to_string(block.iterations) +
                      " times a fragment, the program's loop bodies " + std::to_string(open.loop_body_runs) +
                      " in all, over the limit of " + std::to_string(max_loop_iterations),
                  column);
        in.expect("{");
        block.statement = FragmentLoop{std::move(r), {}, static_cast<int>(iterations), origin(in)};
      }
      open.blocks.push_back(std::move(block));
      return;
    }
    in.fail("expected a statement (FB = nK, register(K) = FB, if …, while …)" +
            std::string(open.blocks.empty() ? "" : " or '}'") + " or the next numbered pass" + in.found());
  }

  void continue_open_pass(Cursor& in) {
    OpenPass& open = *current_->open;
    Pass& last = current_->runnable.program.passes.back();
    if (auto* stages = std::get_if<CombinerPass>(&last)) {
      if (in.next_word() != "unit")
        in.fail("expected 'unit N: …' of the stages pass or the next numbered pass" + in.found());
      unit_line(in, *stages);
      return;
    }
    ShaderPass& shader = std::get<ShaderPass>(last);
    if (static_cast<long long>(shader.program.nodes.size()) < open.nodes) {
      if (in.peek() != 'n')
        in.fail("expected node n" + std::to_string(shader.program.nodes.size()) + " (the shader pass of line " +
                std::to_string(open.line) + " has nodes=" + std::to_string(open.nodes) + ")" + in.found());
      node_line(in, shader);
      return;
    }
    statement_line(in, shader, open);
  }

  // The open pass is complete: every node it announces given, every block closed.
  void close_open_pass() {
    if (!current_ || !current_->open) return;
    OpenPass& open = *current_->open;
    if (const auto* shader = std::get_if<ShaderPass>(&current_->runnable.program.passes.back())) {
      if (static_cast<long long>(shader->program.nodes.size()) < open.nodes)
        throw ParseError{0, "the shader pass of line " + std::to_string(open.line) +
                                " has nodes=" + std::to_string(open.nodes) + ", but only " +
                                std::to_string(shader->program.nodes.size()) + " node lines follow it"};
      if (!open.blocks.empty()) {
        const OpenBlock& block = open.blocks.back();
        throw ParseError{0, std::string("the ") +
                                (std::holds_alternative<FragmentIf>(block.statement) ? "if" : "while") + " of line " +
                                std::to_string(block.line) + " is not closed: expected '}'"};
      }
    }
    current_->open.reset();
  }

  // The program ends at `last_line` (the line before the next header, or the last line).
  void end_program(int last_line) {
    close_open_pass();
    ProgramInProgress& p = *current_;
    const PassProgram& program = p.runnable.program;
    auto fail_at = [](int line, std::size_t column, const std::string& message) {
      throw LocatedError{line, ParseError{column, message}};
    };
    if (static_cast<long long>(program.passes.size()) != p.passes)
      fail_at(last_line, 0,
              "the header (line " + std::to_string(p.header_line) + ") announces " + std::to_string(p.passes) +
                  " passes, the program has " + std::to_string(program.passes.size()));
    if (static_cast<long long>(program.lookup_tables.size()) != p.tables)
      fail_at(last_line, 0,
              "the header (line " + std::to_string(p.header_line) + ") announces " + std::to_string(p.tables) +
                  " lookup tables, the program has " + std::to_string(program.lookup_tables.size()));
    for (const LookupTable& table : program.lookup_tables)
      if (table.entries[3].size() != static_cast<std::size_t>(table.size))
        fail_at(last_line, 0,
                "lookup table '" + table.function + "' lacks its entries (red, green, blue, alpha lines)");
    for (const IndexCheck& c : p.checks) {
      long long count = c.count;
      if (std::string_view(c.what) == "lookup table") count = static_cast<long long>(program.lookup_tables.size());
      if (std::string_view(c.what) == "hidden parameter")
        count = static_cast<long long>(p.runnable.hidden_parameters.size());
      if (c.value >= count)
        fail_at(c.line, c.column,
                std::string(c.what) + " " + std::to_string(c.value) + " does not exist (the program has " +
                    std::to_string(count) + ")");
    }
    programs_.push_back(std::move(p.runnable));
    current_.reset();
  }

  std::vector<RunnableProgram> programs_;
  std::optional<ProgramInProgress> current_;
  int line_number_ = 0;
};

}  // namespace

std::variant<std::vector<RunnableProgram>, PassListError> read_pass_list(const std::string& text) {
  try {
    return ListReader().read(text);
  } catch (const LocatedError& located) {
    return PassListError{located.line, static_cast<int>(located.error.column) + 1, located.error.message};
  }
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
