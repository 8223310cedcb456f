// The ISL preprocessor (spec II.A: "C preprocessor-like #include directives"), token based.
#include "core/lang/preprocessor.h"

#include <filesystem>
#include <map>
#include <set>

#include "core/lang/lexer.h"
#include "core/support/input_file.h"

namespace mpshade::lang {

namespace {

struct Macro {
  std::vector<Token> body;
  SourceRange defined_at;
};

class Preprocessor {
 public:
  Preprocessor(SourceManager& sources, const PreprocessOptions& options, Diagnostics& diagnostics)
      : sources_(sources), options_(options), diagnostics_(diagnostics) {}

  std::vector<Token> run(FileId main_file) {
    process_file(main_file, 0);
    Token end;
    end.kind = TokenKind::end_of_file;
    end.range = end_range_;
    output_.push_back(std::move(end));
    return std::move(output_);
  }

 private:
  // One open conditional (#ifdef / #ifndef): whether its current branch is taken.
  struct Conditional {
    SourceRange opened_at;
    bool parent_active;
    bool branch_taken;
    bool seen_else = false;
  };

  void process_file(FileId file, int depth) {
    std::vector<Token> tokens = lex(sources_, file, diagnostics_);
    include_stack_.push_back(file);
    std::vector<Conditional> conditionals;
    std::size_t at = 0;
    while (at < tokens.size() && tokens[at].kind != TokenKind::end_of_file && !diagnostics_.limit_reached()) {
      bool active = conditionals.empty() || (conditionals.back().parent_active && conditionals.back().branch_taken);
      const Token& token = tokens[at];
      if (token.kind == TokenKind::hash && token.at_line_start) {
        std::size_t end = at + 1;
        while (end < tokens.size() && tokens[end].kind != TokenKind::end_of_file && !tokens[end].at_line_start) ++end;
        directive(tokens, at, end, conditionals, active, file, depth);
        at = end;
        continue;
      }
      if (active) emit(token, 0);
      ++at;
    }
    for (const Conditional& open : conditionals) {
      diagnostics_.error(open.opened_at, "unterminated conditional directive (missing #endif)");
    }
    end_range_ = tokens.back().range;
    include_stack_.pop_back();
  }

  // Appends a token, expanding it if it names a macro. `depth` bounds nested expansion.
  void emit(const Token& token, int depth, const SourceRange* use_site = nullptr) {
    if (token.kind == TokenKind::identifier) {
      auto found = macros_.find(std::string(token.text));
      if (found != macros_.end() && !expanding_.count(found->first)) {
        if (depth > 64) {
          diagnostics_.error(token.range, "macro expansion nested too deeply");
          return;
        }
        SourceRange site = use_site ? *use_site : token.range;
        expanding_.insert(found->first);
        std::vector<Token> body = found->second.body;  // copy: a nested #define cannot happen, but stay safe
        for (const Token& replacement : body) emit(replacement, depth + 1, &site);
        expanding_.erase(found->first);
        return;
      }
    }
    Token copy = token;
    if (use_site) copy.range = *use_site;
    output_.push_back(std::move(copy));
  }

  static std::string spelled(const std::vector<Token>& tokens, std::size_t begin, std::size_t end) {
    std::string text;
    for (std::size_t i = begin; i < end; ++i) {
      if (i > begin) text += ' ';
      text += tokens[i].text;
    }
    return text;
  }

  void directive(const std::vector<Token>& tokens, std::size_t hash, std::size_t end,
                 std::vector<Conditional>& conditionals, bool active, FileId file, int depth) {
    if (hash + 1 >= end) return;  // a lone '#' is the null directive, as in C
    const Token& name_token = tokens[hash + 1];
    std::string name(name_token.text);
    SourceRange whole = SourceRange::spanning(tokens[hash].range, tokens[end - 1].range);
    std::size_t first_argument = hash + 2;

    if (name == "ifdef" || name == "ifndef") {
      bool defined = false;
      if (first_argument >= end || tokens[first_argument].kind == TokenKind::number ||
          tokens[first_argument].kind == TokenKind::string_literal) {
        if (active) diagnostics_.error(name_token.range, "#" + name + " needs a macro name");
      } else {
        defined = macros_.count(std::string(tokens[first_argument].text)) > 0;
        if (first_argument + 1 < end && active) {
          diagnostics_.warning(tokens[first_argument + 1].range, "extra tokens at end of #" + name + " directive");
        }
      }
      conditionals.push_back(Conditional{whole, active, name == "ifdef" ? defined : !defined});
      return;
    }
    if (name == "else") {
      if (conditionals.empty()) {
        diagnostics_.error(whole, "#else without #ifdef or #ifndef");
      } else if (conditionals.back().seen_else) {
        diagnostics_.error(whole, "#else after #else");
      } else {
        conditionals.back().seen_else = true;
        conditionals.back().branch_taken = !conditionals.back().branch_taken;
      }
      return;
    }
    if (name == "endif") {
      if (conditionals.empty()) {
        diagnostics_.error(whole, "#endif without #ifdef or #ifndef");
      } else {
        conditionals.pop_back();
      }
      return;
    }
    if (!active) return;  // other directives in a skipped branch are ignored, even unknown ones

    if (name == "include") {
      include(tokens, first_argument, end, whole, file, depth);
    } else if (name == "define") {
      define(tokens, first_argument, end, name_token);
    } else if (name == "undef") {
      if (first_argument >= end || tokens[first_argument].kind != TokenKind::identifier) {
        diagnostics_.error(name_token.range, "#undef needs a macro name");
      } else {
        macros_.erase(std::string(tokens[first_argument].text));
      }
    } else if (name == "pragma") {
      if (first_argument < end && tokens[first_argument].text == "once") {
        once_only_.insert(canonical(sources_.file(file).path));
      } else {
        diagnostics_.warning(whole, "unknown #pragma ignored");
      }
    } else if (name == "if" || name == "elif") {
      diagnostics_.error(whole, "#" + name + " is not supported; use #ifdef or #ifndef");
      // Treat as a false conditional so that its #endif still balances.
      if (name == "if") conditionals.push_back(Conditional{whole, active, false});
    } else {
      diagnostics_.error(name_token.range, "unknown preprocessor directive '#" + name + "'");
    }
  }

  void define(const std::vector<Token>& tokens, std::size_t first, std::size_t end, const Token& directive_name) {
    if (first >= end || tokens[first].kind == TokenKind::number || tokens[first].kind == TokenKind::string_literal ||
        tokens[first].kind == TokenKind::hash) {
      diagnostics_.error(directive_name.range, "#define needs a macro name");
      return;
    }
    const Token& name = tokens[first];
    // A '(' right after the name (no space) makes a function-like macro, which ISL does not need.
    if (first + 1 < end && tokens[first + 1].kind == TokenKind::l_paren &&
        tokens[first + 1].range.begin.offset == name.range.end.offset) {
      diagnostics_.error(tokens[first + 1].range, "function-like macros are not supported (only object-like #define)");
      return;
    }
    std::vector<Token> body(tokens.begin() + static_cast<std::ptrdiff_t>(first + 1),
                            tokens.begin() + static_cast<std::ptrdiff_t>(end));
    std::string key(name.text);
    auto previous = macros_.find(key);
    if (previous != macros_.end() &&
        spelled(previous->second.body, 0, previous->second.body.size()) != spelled(body, 0, body.size())) {
      diagnostics_.warning(name.range, "'" + key + "' redefined");
      diagnostics_.note(previous->second.defined_at, "previous definition is here");
    }
    macros_[key] = Macro{std::move(body), name.range};
  }

  static std::string canonical(const std::string& path) {
    std::error_code error;
    auto result = std::filesystem::weakly_canonical(path, error);
    return error ? path : result.string();
  }

  void include(const std::vector<Token>& tokens, std::size_t first, std::size_t end, SourceRange whole, FileId file,
               int depth) {
    std::string name;
    bool quoted = false;
    if (first < end && tokens[first].kind == TokenKind::string_literal) {
      name = tokens[first].string_value;
      quoted = true;
      if (first + 1 < end) diagnostics_.warning(tokens[first + 1].range, "extra tokens at end of #include directive");
    } else if (first < end && tokens[first].kind == TokenKind::less) {
      // <name>: rebuilt from the source bytes between the brackets.
      std::size_t close = first + 1;
      while (close < end && tokens[close].kind != TokenKind::greater) ++close;
      if (close >= end) {
        diagnostics_.error(whole, "missing '>' in #include <file>");
        return;
      }
      const std::string& text = sources_.file(file).text;
      std::uint32_t from = tokens[first].range.end.offset, to = tokens[close].range.begin.offset;
      name = text.substr(from, to - from);
    } else {
      diagnostics_.error(whole, "#include expects \"FILENAME\" or <FILENAME>");
      return;
    }
    if (name.empty()) {
      diagnostics_.error(whole, "empty file name in #include");
      return;
    }
    if (depth + 1 > options_.max_include_depth) {
      diagnostics_.error(
          whole, "#include nested too deeply (more than " + std::to_string(options_.max_include_depth) + " levels)");
      return;
    }
    std::vector<std::string> candidates;
    if (quoted) {
      std::filesystem::path folder = std::filesystem::path(sources_.file(file).path).parent_path();
      candidates.push_back((folder / name).string());
    }
    for (const std::string& directory : options_.include_directories) {
      candidates.push_back((std::filesystem::path(directory) / name).string());
    }
    for (const std::string& candidate : candidates) {
      std::error_code error;
      if (!std::filesystem::exists(candidate, error)) continue;
      if (!std::filesystem::is_regular_file(candidate, error)) {
        // A folder or a device of that name is refused, never read (/dev/zero would never end).
        diagnostics_.error(whole, "cannot read '" + candidate +
                                      "': " + input_file_problem(candidate).value_or("is not a regular file"));
        return;
      }
      std::string key = canonical(candidate);
      if (once_only_.count(key)) return;
      for (FileId open : include_stack_) {
        if (canonical(sources_.file(open).path) == key) {
          diagnostics_.error(whole, "#include of '" + name + "' includes itself (include cycle)");
          return;
        }
      }
      std::string reason;
      std::optional<FileId> included = sources_.load_file(candidate, whole.begin, reason);
      if (!included) {
        std::string message = "cannot read '" + candidate;
        message += "': " + reason;
        diagnostics_.error(whole, std::move(message));
        return;
      }
      process_file(*included, depth + 1);
      return;
    }
    std::string searched;
    for (const std::string& candidate : candidates) searched += (searched.empty() ? "" : ", ") + candidate;
    diagnostics_.error(whole,
                       "'" + name + "' file not found (searched: " + (searched.empty() ? "nothing" : searched) + ")");
  }

  SourceManager& sources_;
  const PreprocessOptions& options_;
  Diagnostics& diagnostics_;
  std::map<std::string, Macro> macros_;
  std::set<std::string> expanding_;
  std::set<std::string> once_only_;
  std::vector<FileId> include_stack_;
  std::vector<Token> output_;
  SourceRange end_range_;
};

}  // namespace

std::vector<Token> preprocess(SourceManager& sources, FileId main_file, const PreprocessOptions& options,
                              Diagnostics& diagnostics) {
  return Preprocessor(sources, options, diagnostics).run(main_file);
}

}  // namespace mpshade::lang
