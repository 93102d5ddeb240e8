#pragma once
/// Diagnostics as values (Soufflé-style): collected, sorted, capped, rendered to text by the
/// caller. Library code never prints: it adds diagnostics here and the CLI renders them to stderr.

#include <array>
#include <cstddef>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "grammar/source.hpp"

namespace ksmc::grammar {

enum class Severity { Error, Warning };

struct DiagnosticNote {
  SourceLoc loc;  // may be invalid (a note without location)
  std::string message;
  friend bool operator==(const DiagnosticNote&, const DiagnosticNote&) = default;
};

struct Diagnostic {
  Severity severity = Severity::Error;
  SourceLoc loc;
  std::string message;
  /// For warnings: the name used to switch it off (`-Wno-<name>`), e.g. "mixed-and-or".
  std::string warning_name;
  std::vector<DiagnosticNote> notes;
};

/// Warnings that are off unless asked for (`--W NAME`, the language server's `enabledWarnings`):
/// `single-variable` fires on ordinary formulas (`Advises(p,s) => Professor(p)`).
/// (`implication-not-definition` is on: the trap it names, a derived predicate written with `=>`
/// that stays open-world, is silent otherwise; `--Wno implication-not-definition` for models whose
/// `=>` conclusions are meant, such as a queried `Cancer` in the smokers example.)
inline constexpr std::array<std::string_view, 1> kOffByDefaultWarnings = {"single-variable"};

/// Which warnings are enabled. All are on by default (callers switch kOffByDefaultWarnings off).
struct WarningOptions {
  bool all_off = false;
  std::set<std::string> disabled;  ///< warning names switched off
  bool errors = false;             ///< treat warnings as errors
  [[nodiscard]] bool enabled(const std::string& name) const {
    return !all_off && disabled.count(name) == 0;
  }
};

/// Collects diagnostics of one run. Errors past `max_errors` are counted but not kept.
class Diagnostics {
 public:
  explicit Diagnostics(WarningOptions warnings = {}, std::size_t max_errors = 50)
      : warnings_(std::move(warnings)), max_errors_(max_errors) {}

  /// Adds an error; returns a reference to it so notes can be attached (valid until the next add).
  Diagnostic& error(SourceLoc loc, std::string message);
  /// Adds a warning if enabled (else a dummy that is discarded).
  Diagnostic& warning(const std::string& name, SourceLoc loc, std::string message);

  [[nodiscard]] bool has_errors() const { return error_count_ > 0; }
  [[nodiscard]] std::size_t error_count() const { return error_count_; }
  [[nodiscard]] std::size_t warning_count() const { return warning_count_; }
  /// Kept diagnostics sorted by (file, line, col), errors and warnings interleaved by position.
  [[nodiscard]] std::vector<Diagnostic> sorted() const;
  /// Renders every kept diagnostic as
  ///   file:line:col: error: message     (or `<program>: error: message` when it has no
  ///                                      location; `error: message` without a program)
  ///     <source line>
  ///     <caret>
  ///   file:line:col: note: ...
  /// followed, when errors were dropped by the cap, by a line saying how many.
  [[nodiscard]] std::string render(const SourceManager& sources,
                                   std::string_view program = {}) const;
  void clear();

 private:
  WarningOptions warnings_;
  std::size_t max_errors_;
  std::size_t error_count_ = 0;
  std::size_t warning_count_ = 0;
  std::vector<Diagnostic> items_;
  Diagnostic discarded_;
};

/// Renders one location prefix `file:line:col` (or just `file` / `<unknown>`).
std::string format_location(const SourceManager& sources, SourceLoc loc);

}  // namespace ksmc::grammar
