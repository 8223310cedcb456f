// The ISL recursive-descent parser. Grammar: core/lang/README.md (EBNF), both dialects.
#include "core/lang/parser.h"

#include <cmath>

#include "core/support/internal_error.h"

namespace mpshade::lang {

namespace {

using namespace ast;

class Parser {
 public:
  Parser(const std::vector<Token>& tokens, const ParseOptions& options, Diagnostics& diagnostics)
      : tokens_(tokens), options_(options), diagnostics_(diagnostics) {
    MPSHADE_ASSERT(!tokens_.empty() && tokens_.back().kind == TokenKind::end_of_file,
                   "token stream must end with end_of_file");
  }

  std::unique_ptr<Program> run() {
    auto program = std::make_unique<Program>(SourceRange{tokens_.front().range.begin, tokens_.back().range.end});
    while (!at(TokenKind::end_of_file) && !stopped()) {
      std::size_t before = position_;
      parse_top_level_item(*program);
      if (position_ == before) advance();  // never loop on a token nothing accepts
    }
    return program;
  }

 private:
  // ---- token access ----
  const Token& peek(std::size_t ahead = 0) const {
    std::size_t at = std::min(position_ + ahead, tokens_.size() - 1);
    return tokens_[at];
  }
  bool at(TokenKind kind) const { return peek().kind == kind; }
  const Token& advance() {
    const Token& token = tokens_[position_];
    if (position_ + 1 < tokens_.size()) ++position_;
    return token;
  }
  bool accept(TokenKind kind) {
    if (!at(kind)) return false;
    advance();
    return true;
  }
  SourceRange previous_range() const { return tokens_[position_ == 0 ? 0 : position_ - 1].range; }
  bool stopped() const { return too_deep_ || diagnostics_.limit_reached(); }

  void error(SourceRange range, std::string message) {
    if (too_deep_) return;  // after "nesting too deep" everything else is noise
    diagnostics_.error(range, std::move(message));
  }

  std::string describe(const Token& token) const {
    switch (token.kind) {
      case TokenKind::end_of_file: return "end of file";
      case TokenKind::identifier: return "identifier '" + shortened(token.text) + "'";
      case TokenKind::number: return "number '" + shortened(token.text) + "'";
      case TokenKind::string_literal: return "string literal";
      default: return token_kind_spelling(token.kind);
    }
  }

  // A token's text for a message: a 10 MB identifier must not make a 10 MB diagnostic.
  static std::string shortened(std::string_view text) {
    constexpr std::size_t limit = 40;
    if (text.size() <= limit) return std::string(text);
    return std::string(text.substr(0, limit)) + "...";
  }

  bool expect(TokenKind kind, const char* context) {
    if (accept(kind)) return true;
    error(peek().range,
          std::string("expected ") + token_kind_spelling(kind) + " " + context + ", found " + describe(peek()));
    return false;
  }

  // ---- nesting guard ----
  class Nesting {
   public:
    explicit Nesting(Parser& parser) : parser_(parser) {
      if (++parser_.depth_ > parser_.options_.max_nesting && !parser_.too_deep_) {
        parser_.diagnostics_.error(parser_.peek().range, "nesting too deep (more than " +
                                                             std::to_string(parser_.options_.max_nesting) +
                                                             " levels of statements or expressions)");
        parser_.too_deep_ = true;
      }
    }
    ~Nesting() { --parser_.depth_; }
    Nesting(const Nesting&) = delete;
    Nesting& operator=(const Nesting&) = delete;

   private:
    Parser& parser_;
  };

  // ---- recovery ----
  // Skips to just after the next ';' or to the next '}' of the current level (not consumed).
  void skip_statement() {
    int depth = 0;
    while (!at(TokenKind::end_of_file)) {
      TokenKind kind = peek().kind;
      if (depth == 0 && kind == TokenKind::semicolon) {
        advance();
        return;
      }
      if (depth == 0 && kind == TokenKind::r_brace) return;
      if (kind == TokenKind::l_brace || kind == TokenKind::l_paren || kind == TokenKind::l_bracket) ++depth;
      if ((kind == TokenKind::r_brace || kind == TokenKind::r_paren || kind == TokenKind::r_bracket) && depth > 0) {
        --depth;
        if (depth == 0 && kind == TokenKind::r_brace) {
          advance();
          return;
        }
      }
      advance();
    }
  }

  // ---- types ----
  static bool is_data_class(TokenKind kind) {
    return kind == TokenKind::kw_uniform || kind == TokenKind::kw_parameter || kind == TokenKind::kw_varying;
  }
  static bool is_base_type(TokenKind kind) {
    return kind == TokenKind::kw_float || kind == TokenKind::kw_color || kind == TokenKind::kw_matrix ||
           kind == TokenKind::kw_string;
  }
  static std::optional<ShaderKind> shader_kind(TokenKind kind) {
    switch (kind) {
      case TokenKind::kw_surface: return ShaderKind::surface;
      case TokenKind::kw_atmosphere: return ShaderKind::atmosphere;
      case TokenKind::kw_ambientlight: return ShaderKind::ambientlight;
      case TokenKind::kw_distantlight: return ShaderKind::distantlight;
      case TokenKind::kw_pointlight: return ShaderKind::pointlight;
      default: return std::nullopt;
    }
  }
  bool at_declaration_start() const {
    return is_data_class(peek().kind) ||
           (is_base_type(peek().kind) && peek(1).kind == TokenKind::identifier);  // "float x": missing class
  }

  // value_type = data_class base_type. A missing class is reported and taken as uniform.
  Type parse_value_type() {
    Type type = Type::of(DataClass::uniform, BaseType::error);
    if (is_data_class(peek().kind)) {
      TokenKind kind = advance().kind;
      type.data_class = kind == TokenKind::kw_uniform     ? DataClass::uniform
                        : kind == TokenKind::kw_parameter ? DataClass::parameter
                                                          : DataClass::varying;
    } else {
      error(peek().range, "declaration needs a data class (uniform, parameter or varying) before " + describe(peek()));
    }
    switch (peek().kind) {
      case TokenKind::kw_float: type.base = BaseType::float_; break;
      case TokenKind::kw_color: type.base = BaseType::color; break;
      case TokenKind::kw_matrix: type.base = BaseType::matrix; break;
      case TokenKind::kw_string: type.base = BaseType::string; break;
      default:
        error(peek().range, "expected a type (float, color, matrix or string), found " + describe(peek()));
        return type;
    }
    advance();
    return type;
  }

  // "[N]" or "[]" after a declared name; returns the array size (0 for "[]") or not_array.
  int parse_array_suffix() {
    if (!accept(TokenKind::l_bracket)) return Type::not_array;
    int size = 0;
    if (at(TokenKind::number)) {
      const Token& number = advance();
      double value = number.number;
      if (!(value >= 1 && value <= 65536 && std::floor(value) == value) ||
          number.text.find_first_of(".eE") != std::string_view::npos) {
        error(number.range, "array size must be an integer constant between 1 and 65536");
        size = 1;
      } else {
        size = static_cast<int>(value);
      }
    } else if (!at(TokenKind::r_bracket)) {
      error(peek().range, "array size must be an integer constant, found " + describe(peek()));
      skip_until_bracket();
      return 1;
    }
    expect(TokenKind::r_bracket, "after the array size");
    return size;
  }
  void skip_until_bracket() {
    while (!at(TokenKind::end_of_file) && !at(TokenKind::r_bracket) && !at(TokenKind::semicolon)) advance();
    accept(TokenKind::r_bracket);
  }

  // ---- top level ----
  void parse_top_level_item(Program& program) {
    if (at(TokenKind::kw_table)) {
      if (auto table = parse_table()) program.items.push_back(std::move(table));
      return;
    }
    if (auto kind = shader_kind(peek().kind)) {
      SourceRange begin = advance().range;
      if (auto function = parse_function_rest(begin, kind, Type::of(DataClass::varying, BaseType::color))) {
        program.items.push_back(std::move(function));
      }
      return;
    }
    if (at_declaration_start()) {
      SourceRange begin = peek().range;
      Type type = parse_value_type();
      if (at(TokenKind::identifier) && peek(1).kind == TokenKind::l_paren) {
        if (auto function = parse_function_rest(begin, std::nullopt, type))
          program.items.push_back(std::move(function));
        return;
      }
      std::vector<std::unique_ptr<VarDecl>> declarations;
      parse_declarators(begin, type, declarations);
      for (auto& declaration : declarations) program.items.push_back(std::move(declaration));
      return;
    }
    error(peek().range, "expected a declaration or a shader or function definition, found " + describe(peek()));
    advance();
    skip_to_top_level_item();
  }

  // Top-level recovery: items begin lines, so skip to the next line that begins with a type, a
  // shader kind or 'table'.
  void skip_to_top_level_item() {
    while (!at(TokenKind::end_of_file)) {
      TokenKind kind = peek().kind;
      if (peek().at_line_start &&
          (is_data_class(kind) || is_base_type(kind) || shader_kind(kind) || kind == TokenKind::kw_table)) {
        return;
      }
      advance();
    }
  }

  std::unique_ptr<FunctionDef> parse_function_rest(SourceRange begin, std::optional<ShaderKind> shader, Type result) {
    if (!at(TokenKind::identifier)) {
      error(peek().range,
            "expected a name for the " + std::string(shader ? "shader" : "function") + ", found " + describe(peek()));
      skip_to_top_level_item();
      return nullptr;
    }
    const Token& name = advance();
    auto function = std::make_unique<FunctionDef>(begin, std::string(name.text), name.range);
    function->shader = shader;
    function->result = result;
    if (!expect(TokenKind::l_paren, "after the function name")) {
      skip_to_top_level_item();
      return nullptr;
    }
    // Formal parameters: the spec separates them with ';'; the paper's figures use ','. Both accepted.
    while (!at(TokenKind::r_paren) && !at(TokenKind::end_of_file) && !stopped()) {
      if (!at_declaration_start()) {
        error(peek().range, "expected a formal parameter declaration, found " + describe(peek()));
        while (!at(TokenKind::r_paren) && !at(TokenKind::end_of_file) && !at(TokenKind::l_brace)) advance();
        break;
      }
      SourceRange parameter_begin = peek().range;
      Type type = parse_value_type();
      if (!at(TokenKind::identifier)) {
        error(peek().range, "expected a parameter name, found " + describe(peek()));
        while (!at(TokenKind::r_paren) && !at(TokenKind::end_of_file) && !at(TokenKind::l_brace)) advance();
        break;
      }
      const Token& parameter_name = advance();
      type.array_size = parse_array_suffix();
      auto parameter =
          std::make_unique<VarDecl>(parameter_begin, type, std::string(parameter_name.text), parameter_name.range);
      if (accept(TokenKind::assign)) parameter->initializer = parse_initializer();
      parameter->range = SourceRange::spanning(parameter_begin, previous_range());
      function->parameters.push_back(std::move(parameter));
      if (!accept(TokenKind::semicolon) && !accept(TokenKind::comma)) break;
    }
    if (!expect(TokenKind::r_paren, "at the end of the formal parameters")) {
      while (!at(TokenKind::r_paren) && !at(TokenKind::l_brace) && !at(TokenKind::end_of_file)) advance();
      accept(TokenKind::r_paren);
    }
    if (!at(TokenKind::l_brace)) {
      error(peek().range, "expected '{' to begin the body of '" + function->name + "', found " + describe(peek()));
      skip_to_top_level_item();
      return nullptr;
    }
    function->body = parse_block();
    function->range = SourceRange::spanning(begin, previous_range());
    return function;
  }

  std::unique_ptr<VarDecl> parse_table() {
    SourceRange begin = advance().range;  // 'table'
    if (!at(TokenKind::identifier)) {
      error(peek().range, "expected a table name after 'table', found " + describe(peek()));
      skip_statement();
      return nullptr;
    }
    const Token& name = advance();
    // Element type (float or color) and size are decided by the checker from the initialiser.
    auto table = std::make_unique<VarDecl>(begin, Type{DataClass::uniform, BaseType::error, 0}, std::string(name.text),
                                           name.range);
    table->table_form = true;
    if (!expect(TokenKind::assign, "after the table name")) {
      skip_statement();
      return nullptr;
    }
    if (!at(TokenKind::l_brace)) {
      error(peek().range, "expected '{' to begin the table entries, found " + describe(peek()));
      skip_statement();
      return nullptr;
    }
    table->initializer = parse_initializer();
    expect(TokenKind::semicolon, "after the table");
    table->range = SourceRange::spanning(begin, previous_range());
    return table;
  }

  // declarator { "," declarator } ";"  (several names: the older form of the paper's Figure 3).
  void parse_declarators(SourceRange begin, Type type, std::vector<std::unique_ptr<VarDecl>>& out) {
    bool first = true;
    do {
      if (!at(TokenKind::identifier)) {
        error(peek().range, "expected a variable name, found " + describe(peek()));
        skip_statement();
        return;
      }
      const Token& name = advance();
      Type declared = type;
      declared.array_size = parse_array_suffix();
      auto declaration =
          std::make_unique<VarDecl>(first ? begin : name.range, declared, std::string(name.text), name.range);
      declaration->shares_declaration = !first;
      if (accept(TokenKind::assign)) declaration->initializer = parse_initializer();
      declaration->range = SourceRange::spanning(first ? begin : name.range, previous_range());
      out.push_back(std::move(declaration));
      first = false;
    } while (accept(TokenKind::comma) && !stopped());
    if (!accept(TokenKind::semicolon)) {
      error(peek().range, "expected ';' after the declaration, found " + describe(peek()));
      skip_statement();
    }
  }

  // initializer = expression | "{" initializer { "," initializer } [ "," ] "}"
  ExprPtr parse_initializer() {
    if (!at(TokenKind::l_brace)) return parse_expression();
    Nesting nesting(*this);
    if (stopped()) return std::make_unique<ErrorExpr>(peek().range);
    SourceRange begin = advance().range;
    std::vector<ExprPtr> elements;
    while (!at(TokenKind::r_brace) && !at(TokenKind::end_of_file) && !stopped()) {
      elements.push_back(parse_initializer());
      if (!accept(TokenKind::comma)) break;
    }
    // Figure 3 as printed closes an entry with ')': "{0,.4,0,1) };". That is a typo, not a form.
    expect(TokenKind::r_brace, "at the end of the initialiser list");
    return std::make_unique<Aggregate>(SourceRange::spanning(begin, previous_range()), std::move(elements), false);
  }

  // ---- statements ----
  // Not a nesting level of its own: a block statement is counted by parse_statement_into.
  std::unique_ptr<Block> parse_block() {
    const Token& open = advance();  // '{'
    auto block = std::make_unique<Block>(open.range);
    while (!at(TokenKind::r_brace) && !at(TokenKind::end_of_file) && !stopped()) {
      std::size_t before = position_;
      parse_statement_into(block->statements);
      if (position_ == before) {
        error(peek().range, "unexpected " + describe(peek()));
        advance();
      }
    }
    if (!accept(TokenKind::r_brace) && !stopped()) {
      error(peek().range, "expected '}' at " + describe(peek()));
      diagnostics_.note(open.range, "to match this '{'");
    }
    block->range = SourceRange::spanning(open.range, previous_range());
    return block;
  }

  StmtPtr parse_statement() {
    std::vector<StmtPtr> statements;
    parse_statement_into(statements);
    if (statements.empty()) return nullptr;
    if (statements.size() == 1) return std::move(statements.front());
    // Several declarations as the body of an if: wrap them so the tree keeps one statement there.
    auto block = std::make_unique<Block>(SourceRange::spanning(statements.front()->range, statements.back()->range));
    block->statements = std::move(statements);
    return block;
  }

  void parse_statement_into(std::vector<StmtPtr>& out) {
    Nesting nesting(*this);
    if (stopped()) return;
    const Token& first = peek();
    switch (first.kind) {
      case TokenKind::l_brace: out.push_back(parse_block()); return;
      case TokenKind::kw_if: out.push_back(parse_if()); return;
      case TokenKind::kw_repeat:
      case TokenKind::kw_while: out.push_back(parse_loop()); return;
      case TokenKind::kw_return: {
        SourceRange begin = advance().range;
        ExprPtr value;
        if (!at(TokenKind::semicolon)) value = parse_expression();
        if (!accept(TokenKind::semicolon)) {
          error(peek().range, "expected ';' after the return value, found " + describe(peek()));
          skip_statement();
        }
        out.push_back(std::make_unique<Return>(SourceRange::spanning(begin, previous_range()), std::move(value)));
        return;
      }
      case TokenKind::semicolon:
        diagnostics_.warning(first.range, "empty statement");
        advance();
        return;
      case TokenKind::kw_else:
        error(first.range, "'else' without a matching 'if'");
        advance();
        return;
      default: break;
    }
    if (at_declaration_start()) {
      SourceRange begin = peek().range;
      Type type = parse_value_type();
      std::vector<std::unique_ptr<VarDecl>> declarations;
      parse_declarators(begin, type, declarations);
      for (auto& declaration : declarations) out.push_back(std::move(declaration));
      return;
    }
    if (first.kind == TokenKind::kw_table) {
      error(first.range, "a table must be declared at file scope");
      parse_table();  // parsed for recovery, then dropped
      return;
    }
    if (auto statement = parse_assignment_or_call()) out.push_back(std::move(statement));
  }

  StmtPtr parse_if() {
    SourceRange begin = advance().range;
    ExprPtr condition = parse_parenthesised_condition("if");
    StmtPtr then_branch = parse_statement();
    StmtPtr else_branch;
    if (accept(TokenKind::kw_else)) else_branch = parse_statement();
    return std::make_unique<If>(SourceRange::spanning(begin, previous_range()), std::move(condition),
                                std::move(then_branch), std::move(else_branch));
  }

  StmtPtr parse_loop() {
    bool is_repeat = at(TokenKind::kw_repeat);
    SourceRange begin = advance().range;
    ExprPtr head = parse_parenthesised_condition(is_repeat ? "repeat" : "while");
    StmtPtr body = parse_statement();
    SourceRange range = SourceRange::spanning(begin, previous_range());
    if (is_repeat) return std::make_unique<Repeat>(range, std::move(head), std::move(body));
    return std::make_unique<While>(range, std::move(head), std::move(body));
  }

  ExprPtr parse_parenthesised_condition(const char* keyword) {
    if (!expect(TokenKind::l_paren, (std::string("after '") + keyword + "'").c_str())) {
      return std::make_unique<ErrorExpr>(peek().range);
    }
    ExprPtr condition = parse_expression();
    if (!expect(TokenKind::r_paren, (std::string("to close the '") + keyword + "' condition").c_str()) &&
        !starts_statement(peek().kind)) {
      while (!at(TokenKind::end_of_file) && !at(TokenKind::r_paren) && !at(TokenKind::l_brace) &&
             !at(TokenKind::semicolon)) {
        advance();
      }
      accept(TokenKind::r_paren);
    }
    return condition;
  }

  static bool starts_statement(TokenKind kind) {
    return kind == TokenKind::identifier || kind == TokenKind::l_brace || kind == TokenKind::kw_if ||
           kind == TokenKind::kw_repeat || kind == TokenKind::kw_while || kind == TokenKind::kw_return ||
           is_data_class(kind);
  }

  static std::optional<AssignOp> assign_op(TokenKind kind) {
    switch (kind) {
      case TokenKind::assign: return AssignOp::assign;
      case TokenKind::plus_assign: return AssignOp::add;
      case TokenKind::minus_assign: return AssignOp::subtract;
      case TokenKind::star_assign: return AssignOp::multiply;
      case TokenKind::slash_assign: return AssignOp::divide;
      default: return std::nullopt;
    }
  }

  StmtPtr parse_assignment_or_call() {
    SourceRange begin = peek().range;
    ExprPtr target = parse_expression();
    if (stopped()) return nullptr;
    auto op = assign_op(peek().kind);
    if (!op) {
      if (target->kind == NodeKind::Call && at(TokenKind::semicolon)) {
        advance();
        return std::make_unique<CallStmt>(SourceRange::spanning(begin, previous_range()), std::move(target));
      }
      if (target->kind != NodeKind::ErrorExpr) {
        error(peek().range,
              "expected an assignment operator (=, +=, -=, *=, /=) after the expression, found " + describe(peek()));
      }
      skip_statement();
      return nullptr;
    }
    advance();
    std::vector<ExprPtr> targets;
    targets.push_back(std::move(target));
    ExprPtr value = parse_expression();
    // Older chained form of the paper's bump shader: m[0][3] = m[1][3] = m[2][3] = 0.;
    while (*op == AssignOp::assign && at(TokenKind::assign) && !stopped()) {
      advance();
      targets.push_back(std::move(value));
      value = parse_expression();
    }
    if (assign_op(peek().kind)) {
      error(peek().range, "a chained assignment can only use '='");
      skip_statement();
      return nullptr;
    }
    if (!accept(TokenKind::semicolon)) {
      if (value->kind != NodeKind::ErrorExpr) {
        error(peek().range, "expected ';' after the assignment, found " + describe(peek()));
      }
      skip_statement();
    }
    return std::make_unique<Assign>(SourceRange::spanning(begin, previous_range()), *op, std::move(targets),
                                    std::move(value));
  }

  // ---- expressions: precedence climbing over || && == != < <= > >= + - * / ----
  static std::optional<BinaryOp> binary_op(TokenKind kind) {
    switch (kind) {
      case TokenKind::or_or: return BinaryOp::logical_or;
      case TokenKind::and_and: return BinaryOp::logical_and;
      case TokenKind::equal: return BinaryOp::equal;
      case TokenKind::not_equal: return BinaryOp::not_equal;
      case TokenKind::less: return BinaryOp::less;
      case TokenKind::less_equal: return BinaryOp::less_equal;
      case TokenKind::greater: return BinaryOp::greater;
      case TokenKind::greater_equal: return BinaryOp::greater_equal;
      case TokenKind::plus: return BinaryOp::add;
      case TokenKind::minus: return BinaryOp::subtract;
      case TokenKind::star: return BinaryOp::multiply;
      case TokenKind::slash: return BinaryOp::divide;
      default: return std::nullopt;
    }
  }

  ExprPtr parse_expression() { return parse_binary(1); }

  ExprPtr parse_binary(int minimum_precedence) {
    Nesting nesting(*this);
    if (stopped()) return std::make_unique<ErrorExpr>(peek().range);
    ExprPtr left = parse_unary();
    // Each operator of a left-associative chain adds one level to the tree: count it, so that a
    // million-term sum is refused like a million nested parentheses.
    int chain = 0;
    while (!stopped()) {
      auto op = binary_op(peek().kind);
      if (!op || binary_op_precedence(*op) < minimum_precedence) break;
      advance();
      ExprPtr right = parse_binary(binary_op_precedence(*op) + 1);
      SourceRange range = SourceRange::spanning(left->range, right->range);
      left = std::make_unique<Binary>(range, *op, std::move(left), std::move(right));
      if (++chain > options_.max_nesting && !too_deep_) {
        diagnostics_.error(peek().range, "nesting too deep (more than " + std::to_string(options_.max_nesting) +
                                             " operators in one chain)");
        too_deep_ = true;
      }
    }
    return left;
  }

  ExprPtr parse_unary() {
    Nesting nesting(*this);
    if (stopped()) return std::make_unique<ErrorExpr>(peek().range);
    if (at(TokenKind::minus) || at(TokenKind::bang)) {
      const Token& op = advance();
      ExprPtr operand = parse_unary();
      SourceRange range = SourceRange::spanning(op.range, operand->range);
      return std::make_unique<Unary>(range, op.kind == TokenKind::minus ? UnaryOp::negate : UnaryOp::logical_not,
                                     std::move(operand));
    }
    if (at(TokenKind::plus)) {
      error(peek().range, "ISL has no unary '+'");
      advance();
      return parse_unary();
    }
    return parse_postfix(parse_primary());
  }

  ExprPtr parse_postfix(ExprPtr expr) {
    int chain = 0;
    while (!stopped()) {
      if (at(TokenKind::l_bracket)) {
        advance();
        ExprPtr index = parse_expression();
        expect(TokenKind::r_bracket, "to close the index");
        expr = std::make_unique<Index>(SourceRange::spanning(expr->range, previous_range()), std::move(expr),
                                       std::move(index));
      } else if (at(TokenKind::dot)) {
        advance();
        if (!at(TokenKind::identifier)) {
          error(peek().range, "expected channel letters (r, g, b, a) after '.', found " + describe(peek()));
          return std::make_unique<ErrorExpr>(expr->range);
        }
        const Token& channels = advance();
        expr = std::make_unique<ChannelMask>(SourceRange::spanning(expr->range, channels.range), std::move(expr),
                                             std::string(channels.text));
      } else {
        break;
      }
      if (++chain > options_.max_nesting && !too_deep_) {
        diagnostics_.error(peek().range, "nesting too deep (more than " + std::to_string(options_.max_nesting) +
                                             " indexes in one chain)");
        too_deep_ = true;
      }
    }
    return expr;
  }

  ExprPtr parse_call(const Token& name) {
    advance();  // '('
    std::vector<ExprPtr> arguments;
    while (!at(TokenKind::r_paren) && !at(TokenKind::end_of_file) && !stopped()) {
      arguments.push_back(parse_expression());
      if (!accept(TokenKind::comma)) break;
    }
    if (!accept(TokenKind::r_paren) && !stopped()) {
      if (at(TokenKind::semicolon)) {
        error(peek().range, "expected ')' to close the arguments of '" + std::string(name.text) + "', found ';'");
      } else {
        error(peek().range,
              "expected ',' or ')' in the arguments of '" + std::string(name.text) + "', found " + describe(peek()));
      }
      return std::make_unique<ErrorExpr>(SourceRange::spanning(name.range, previous_range()));
    }
    return std::make_unique<Call>(SourceRange::spanning(name.range, previous_range()), std::string(name.text),
                                  name.range, std::move(arguments));
  }

  ExprPtr parse_primary() {
    const Token& token = peek();
    switch (token.kind) {
      case TokenKind::number:
        advance();
        return std::make_unique<FloatLiteral>(token.range, token.number, std::string(token.text));
      case TokenKind::string_literal:
        advance();
        return std::make_unique<StringLiteral>(token.range, token.string_value);
      case TokenKind::identifier:
      case TokenKind::kw_color:
      case TokenKind::kw_matrix:
        advance();
        if (at(TokenKind::l_paren)) return parse_call(token);
        if (token.kind != TokenKind::identifier) {
          error(peek().range, "expected '(' after '" + std::string(token.text) + "'");
          return std::make_unique<ErrorExpr>(token.range);
        }
        return std::make_unique<VariableRef>(token.range, std::string(token.text));
      case TokenKind::l_paren: {
        SourceRange begin = advance().range;
        ExprPtr inner = parse_expression();
        if (at(TokenKind::comma)) {
          // Older form of the paper's bump shader: a parenthesised list as a matrix or color value.
          std::vector<ExprPtr> elements;
          elements.push_back(std::move(inner));
          while (accept(TokenKind::comma) && !stopped()) elements.push_back(parse_expression());
          expect(TokenKind::r_paren, "to close the parenthesised list");
          return std::make_unique<Aggregate>(SourceRange::spanning(begin, previous_range()), std::move(elements), true);
        }
        if (!expect(TokenKind::r_paren, "to close the parenthesis")) return std::make_unique<ErrorExpr>(inner->range);
        return inner;
      }
      case TokenKind::l_brace: return parse_initializer();
      default: break;
    }
    error(token.range, "expected an expression, found " + describe(token));
    return std::make_unique<ErrorExpr>(token.range);
  }

  const std::vector<Token>& tokens_;
  const ParseOptions& options_;
  Diagnostics& diagnostics_;
  std::size_t position_ = 0;
  int depth_ = 0;
  bool too_deep_ = false;
};

}  // namespace

std::unique_ptr<ast::Program> parse(const std::vector<Token>& tokens, const ParseOptions& options,
                                    Diagnostics& diagnostics) {
  return Parser(tokens, options, diagnostics).run();
}

}  // namespace mpshade::lang
