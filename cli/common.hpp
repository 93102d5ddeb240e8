#pragma once
/// Shared CLI plumbing: exit codes, diagnostics to stderr, atomic output files, Ctrl-C.

#include <atomic>
#include <chrono>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "grammar/diagnostics.hpp"
#include "grammar/source.hpp"

namespace CLI {
class App;
}

namespace ksmc::cli {

/// Exit codes of every subcommand (docs/errors.md). kBadInput also covers runs that cannot give
/// an answer: a size bound, a time bound reached before any result, inference that cannot run.
enum ExitCode : int { kOk = 0, kCheckFailed = 1, kBadInput = 2, kInterrupted = 130 };

/// A subcommand's work, set by the subcommand's callback after parsing and run by main.
using Runner = std::function<int()>;

/// Warning switches shared by all subcommands (-w to silence all, --Wno NAME, --Werror).
struct WarningFlags {
  bool quiet = false;
  std::vector<std::string> disabled;
  std::vector<std::string> enabled;  ///< warnings that are off by default, switched on (--W)
  bool as_errors = false;
  [[nodiscard]] grammar::WarningOptions options() const;
};
void add_warning_flags(CLI::App& cmd, WarningFlags& flags);

/// Prints all diagnostics to stderr (rendered with source lines and carets). A diagnostic
/// without a location is prefixed by `command` ("ksmc ground: error: ..."), as print_error does.
void print_diagnostics(const grammar::Diagnostics& diags, const grammar::SourceManager& sources,
                       std::string_view command = "ksmc");

/// The one form of a message that points into no input file (docs/errors.md):
///   `<command>: error: <message>` on stderr, e.g. "ksmc infer: error: no query: ...".
void print_error(std::string_view command, std::string_view message);
/// An error message of a library that starts with the file it is about ("FILE: PATH: msg",
/// "FILE:LINE:COL: msg", as scene::SceneError gives) in the located form: `FILE: error: PATH:
/// msg`, `FILE:LINE:COL: error: msg`; a message that does not start with `path` as print_error.
void print_file_error(std::string_view command, std::string_view path, std::string_view text);
/// `<command>: note: <message>` and `<command>: warning: <message>` likewise.
void print_note(std::string_view command, std::string_view message);
void print_warning(std::string_view command, std::string_view message);

/// The time bound of one run (`--max-seconds`), counted from when the command starts, shared by
/// its phases (grounding, then sampling gets what is left).
class TimeBound {
 public:
  using Clock = std::chrono::steady_clock;
  /// max_seconds 0: no bound.
  explicit TimeBound(double max_seconds = 0);
  [[nodiscard]] bool bounded() const { return max_seconds_ > 0; }
  [[nodiscard]] double max_seconds() const { return max_seconds_; }
  /// The deadline, or Clock::time_point::max() without a bound.
  [[nodiscard]] Clock::time_point deadline() const { return deadline_; }
  /// Seconds left for a phase that takes a relative bound (0 means none, so at least 1 ms is
  /// returned once the bound has passed); 0 without a bound.
  [[nodiscard]] double remaining_seconds() const;
  /// Seconds since the start.
  [[nodiscard]] double elapsed_seconds() const;

 private:
  double max_seconds_;
  Clock::time_point start_;
  Clock::time_point deadline_;
};
/// Registers `--max-seconds` (a non-negative number of seconds, 0 = no bound) on a command.
void add_max_seconds_option(CLI::App& cmd, double& max_seconds, const std::string& what);

/// Empty when `path` can be opened for reading, else "cannot read PATH: <reason>" (also for a
/// folder). Commands check their input files with it first, so an unreadable file is reported
/// the same way by all of them.
std::string unreadable_file(const std::string& path);

/// Empty when `dir` may become an output folder (it does not exist, or is an empty folder, and
/// its parent exists); otherwise why not, naming it.
std::string check_new_folder(const std::string& dir);

/// Writes `content` to `path` atomically: a temporary file beside it, then rename. Nothing is left
/// behind on failure. Returns an error message, or empty on success.
std::string write_file_atomically(const std::string& path, const std::string& content);
/// A command's main output: `text` to `path` (atomically) or, when `path` is empty, to stdout.
/// Returns kOk, or kBadInput after printing `<command>: error: cannot write ...`.
int write_output(std::string_view command, const std::string& path, const std::string& text);

/// Set by SIGINT/SIGTERM while a command runs; the grounder and samplers poll it. Installed by
/// main(). A command that sees it set writes nothing (`infer` while sampling: the marginals so
/// far) and returns kInterrupted. A second signal ends the process at once with exit code 130.
const std::atomic<bool>* interrupt_flag();
void install_interrupt_handler();
/// Prints "<command>: interrupted after <what>; nothing written" and returns kInterrupted.
int report_interrupted(std::string_view command, std::string_view what);

/// True when stderr is a terminal (progress is shown only then).
bool stderr_is_terminal();

}  // namespace ksmc::cli
