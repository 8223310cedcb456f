// GCC-style rendering of front-end diagnostics.
#include "core/lang/diagnostics.h"

#include <algorithm>

namespace mpshade::lang {

namespace {

const char* severity_label(Severity severity) {
  switch (severity) {
    case Severity::note: return "note";
    case Severity::warning: return "warning";
    case Severity::error: return "error";
  }
  return "?";
}

// Shows a source line safely: control bytes and non-ASCII bytes become spaces in the caret line's
// reckoning only by position, so we print printable ASCII as is and everything else as '?'. A line
// longer than the window (a 10 MB line) is cut to a window around the column.
constexpr std::size_t shown_width = 160;

}  // namespace

Diagnostics::Diagnostics(const SourceManager& sources, std::size_t error_limit)
    : sources_(sources), error_limit_(error_limit) {}

void Diagnostics::add(Severity severity, SourceRange range, std::string message) {
  if (severity == Severity::error) {
    ++error_count_;
    if (error_count_ > error_limit_) {
      last_dropped_ = true;
      return;
    }
  } else {
    ++warning_count_;
    if (error_count_ >= error_limit_) {
      last_dropped_ = true;
      return;
    }
  }
  last_dropped_ = false;
  diagnostics_.push_back(Diagnostic{severity, range, std::move(message), {}});
}

void Diagnostics::error(SourceRange range, std::string message) { add(Severity::error, range, std::move(message)); }

void Diagnostics::warning(SourceRange range, std::string message) { add(Severity::warning, range, std::move(message)); }

void Diagnostics::note(SourceRange range, std::string message) {
  if (last_dropped_ || diagnostics_.empty()) return;
  diagnostics_.back().notes.push_back(Diagnostic{Severity::note, range, std::move(message), {}});
}

std::string Diagnostics::render_one(const Diagnostic& diagnostic, bool with_include_chain) const {
  std::string out;
  const SourceRange& range = diagnostic.range;
  if (!range.valid()) {
    out += std::string(severity_label(diagnostic.severity)) + ": " + diagnostic.message + "\n";
    return out;
  }
  const SourceFile& file = sources_.file(range.begin.file);
  if (with_include_chain) {
    // Outermost last, as GCC prints it: "In file included from a.isl:3:" then "                 from ...".
    std::vector<SourceLocation> chain;
    for (SourceLocation at = file.included_from; at.valid() && chain.size() < 200;
         at = sources_.file(at.file).included_from) {
      chain.push_back(at);
    }
    for (std::size_t i = 0; i < chain.size(); ++i) {
      out += i == 0 ? "In file included from " : "                 from ";
      out += sources_.file(chain[i].file).path + ":" + std::to_string(chain[i].line);
      out += i + 1 == chain.size() ? ":\n" : ",\n";
    }
  }
  out += file.path + ":" + std::to_string(range.begin.line) + ":" + std::to_string(range.begin.column) + ": " +
         severity_label(diagnostic.severity) + ": " + diagnostic.message + "\n";

  std::string_view line = sources_.line_text(range.begin.file, range.begin.line);
  std::size_t caret = range.begin.column == 0 ? 0 : range.begin.column - 1;
  std::size_t length = 1;
  if (range.end.valid() && range.end.file == range.begin.file && range.end.line == range.begin.line &&
      range.end.column > range.begin.column) {
    length = range.end.column - range.begin.column;
  }
  std::size_t window_begin = 0;
  if (line.size() > shown_width) {
    window_begin = caret > shown_width / 2 ? caret - shown_width / 2 : 0;
    window_begin = std::min(window_begin, line.size() - std::min(line.size(), shown_width));
  }
  std::string_view shown = line.substr(std::min(window_begin, line.size()), shown_width);
  std::string shown_line = " ";
  for (char c : shown) {
    auto byte = static_cast<unsigned char>(c);
    shown_line += byte == '\t' ? ' ' : (byte >= 0x20 && byte < 0x7f ? c : '?');
  }
  out += shown_line + "\n";
  std::size_t caret_in_window = caret >= window_begin ? caret - window_begin : 0;
  caret_in_window = std::min(caret_in_window, shown.size());
  length = std::max<std::size_t>(1, std::min(length, shown_width - std::min(caret_in_window, shown_width)));
  out += " " + std::string(caret_in_window, ' ') + "^" + std::string(length - 1, '~') + "\n";
  return out;
}

std::string Diagnostics::render(const Diagnostic& diagnostic) const {
  std::string out = render_one(diagnostic, true);
  for (const Diagnostic& note : diagnostic.notes) out += render_one(note, false);
  return out;
}

std::string Diagnostics::render_all() const {
  std::string out;
  for (const Diagnostic& diagnostic : diagnostics_) out += render(diagnostic);
  if (error_count_ >= error_limit_) {
    out += "fatal error: too many errors (" + std::to_string(error_count_) + "); stopped after the first " +
           std::to_string(error_limit_) + "\n";
  }
  return out;
}

}  // namespace mpshade::lang
