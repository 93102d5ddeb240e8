#pragma once
/// Shared CLI plumbing: exit codes, diagnostics to stderr, atomic output files, Ctrl-C.

#include <atomic>
#include <functional>
#include <string>

#include "grammar/diagnostics.hpp"
#include "grammar/source.hpp"

namespace CLI {
class App;
}

namespace ksmc::cli {

/// Exit codes of every subcommand.
enum ExitCode : int { kOk = 0, kCheckFailed = 1, kBadInput = 2 };

/// A subcommand's work, set by the subcommand's callback after parsing and run by main.
using Runner = std::function<int()>;

/// Warning switches shared by all subcommands (-w to silence all, --Wno NAME, --Werror).
struct WarningFlags {
  bool quiet = false;
  std::vector<std::string> disabled;
  bool as_errors = false;
  [[nodiscard]] grammar::WarningOptions options() const;
};
void add_warning_flags(CLI::App& cmd, WarningFlags& flags);

/// Prints all diagnostics to stderr (rendered with source lines and carets).
void print_diagnostics(const grammar::Diagnostics& diags, const grammar::SourceManager& sources);

/// Writes `content` to `path` atomically: a temporary file beside it, then rename. Nothing is left
/// behind on failure. Returns an error message, or empty on success.
std::string write_file_atomically(const std::string& path, const std::string& content);

/// Set by SIGINT/SIGTERM while a command runs; samplers poll it. Installed by main().
const std::atomic<bool>* interrupt_flag();
void install_interrupt_handler();

/// True when stderr is a terminal (progress is shown only then).
bool stderr_is_terminal();

}  // namespace ksmc::cli
