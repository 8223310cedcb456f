// Collects the user-facing diagnostics of the front end (errors, warnings, notes) and renders them
// GCC style: "path:line:col: error: message", the source line, a caret, and the include chain.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/lang/source_manager.h"

namespace mpshade::lang {

enum class Severity { note, warning, error };

struct Diagnostic {
  Severity severity = Severity::error;
  SourceRange range;  // may be invalid for diagnostics about the command line or a whole file
  std::string message;
  std::vector<Diagnostic> notes;  // "note: previous definition is here", attached to this diagnostic
};

class Diagnostics {
 public:
  // After `error_limit` errors further errors are counted but dropped, and stages poll limit_reached()
  // to stop early: a megabyte of garbage must not produce a megabyte of messages.
  explicit Diagnostics(const SourceManager& sources, std::size_t error_limit = 50);

  void error(SourceRange range, std::string message);
  void warning(SourceRange range, std::string message);
  // Attaches a note to the diagnostic reported last (dropped if that one was dropped).
  void note(SourceRange range, std::string message);

  bool has_errors() const { return error_count_ > 0; }
  std::size_t error_count() const { return error_count_; }
  std::size_t warning_count() const { return warning_count_; }
  bool limit_reached() const { return error_count_ >= error_limit_; }
  const std::vector<Diagnostic>& all() const { return diagnostics_; }

  // One diagnostic with its include chain, source line, caret and notes.
  std::string render(const Diagnostic& diagnostic) const;
  // Every diagnostic in report order, plus a closing line when the error limit dropped some.
  std::string render_all() const;

 private:
  void add(Severity severity, SourceRange range, std::string message);
  std::string render_one(const Diagnostic& diagnostic, bool with_include_chain) const;

  const SourceManager& sources_;
  std::size_t error_limit_;
  std::size_t error_count_ = 0;
  std::size_t warning_count_ = 0;
  bool last_dropped_ = false;
  std::vector<Diagnostic> diagnostics_;
};

}  // namespace mpshade::lang
