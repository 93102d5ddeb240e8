#include "cli/common.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>

namespace ksmc::cli {

grammar::WarningOptions WarningFlags::options() const {
  grammar::WarningOptions w;
  w.all_off = quiet;
  for (std::string_view name : grammar::kOffByDefaultWarnings) {
    if (std::find(enabled.begin(), enabled.end(), name) == enabled.end()) {
      w.disabled.emplace(name);
    }
  }
  w.disabled.insert(disabled.begin(), disabled.end());
  w.errors = as_errors;
  return w;
}

void add_warning_flags(CLI::App& cmd, WarningFlags& flags) {
  cmd.add_flag("-w,--no-warnings", flags.quiet, "Do not print warnings");
  cmd.add_option("--Wno", flags.disabled,
                 "Switch off one warning by name (e.g. mixed-and-or, unused-predicate); "
                 "repeatable");
  cmd.add_option("--W", flags.enabled,
                 "Switch on a warning that is off by default (single-variable); repeatable");
  cmd.add_flag("--Werror", flags.as_errors, "Treat warnings as errors");
}

void print_diagnostics(const grammar::Diagnostics& diags, const grammar::SourceManager& sources,
                       std::string_view command) {
  std::string text = diags.render(sources, command);
  if (!text.empty()) std::cerr << text << std::flush;
}

void print_error(std::string_view command, std::string_view message) {
  std::cerr << command << ": error: " << message << '\n' << std::flush;
}
void print_file_error(std::string_view command, std::string_view path, std::string_view text) {
  if (path.empty() || text.substr(0, path.size()) != path) return print_error(command, text);
  std::string_view rest = text.substr(path.size());
  // ":LINE:COL: " stays with the file name.
  std::size_t i = 0;
  int numbers = 0;
  while (numbers < 2 && i < rest.size() && rest[i] == ':') {
    std::size_t j = i + 1;
    while (j < rest.size() && std::isdigit(static_cast<unsigned char>(rest[j])) != 0) ++j;
    if (j == i + 1) break;
    i = j;
    ++numbers;
  }
  if (numbers == 1) i = 0;  // "FILE:12" alone is no location of ours
  if (rest.substr(i, 2) != ": ") return print_error(command, text);
  std::cerr << path << rest.substr(0, i) << ": error: " << rest.substr(i + 2) << '\n' << std::flush;
}

void print_note(std::string_view command, std::string_view message) {
  std::cerr << command << ": note: " << message << '\n' << std::flush;
}
void print_warning(std::string_view command, std::string_view message) {
  std::cerr << command << ": warning: " << message << '\n' << std::flush;
}

TimeBound::TimeBound(double max_seconds)
    : max_seconds_(max_seconds > 0 && std::isfinite(max_seconds) ? max_seconds : 0),
      start_(Clock::now()),
      deadline_(Clock::time_point::max()) {
  if (max_seconds_ > 0) {
    deadline_ = start_ + std::chrono::duration_cast<Clock::duration>(
                             std::chrono::duration<double>(max_seconds_));
  }
}

double TimeBound::elapsed_seconds() const {
  return std::chrono::duration<double>(Clock::now() - start_).count();
}

double TimeBound::remaining_seconds() const {
  if (!bounded()) return 0;
  return std::max(1e-3, max_seconds_ - elapsed_seconds());
}

void add_max_seconds_option(CLI::App& cmd, double& max_seconds, const std::string& what) {
  cmd.add_option("--max-seconds", max_seconds,
                 "Time bound of the whole run in seconds (0 = none): " + what)
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
}

std::string unreadable_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return "cannot read " + path + ": is a directory";
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return "cannot read " + path + ": " +
           (errno != 0 ? std::strerror(errno) : "cannot open the file");
  }
  return {};
}

std::string check_new_folder(const std::string& dir) {
  std::error_code ec;
  const std::filesystem::path p(dir);
  if (std::filesystem::exists(p, ec)) {
    if (!std::filesystem::is_directory(p, ec)) return dir + ": exists and is not a folder";
    if (!std::filesystem::is_empty(p, ec)) return dir + ": folder exists and is not empty";
  }
  const std::filesystem::path parent = std::filesystem::absolute(p, ec).parent_path();
  if (!std::filesystem::is_directory(parent, ec))
    return dir + ": parent folder " + parent.string() + " does not exist";
  return {};
}

std::string write_file_atomically(const std::string& path, const std::string& content) {
  namespace fs = std::filesystem;
  fs::path target(path);
  fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return "cannot write " + path + ": no such directory";
  std::random_device rd;
  fs::path tmp = dir / ("." + target.filename().string() + ".tmp" + std::to_string(rd()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return "cannot write " + path + ": cannot create a file in " + dir.string();
    out << content;
    out.flush();
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      return "cannot write " + path + ": write failed";
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    return "cannot write " + path + ": " + ec.message();
  }
  return {};
}

int write_output(std::string_view command, const std::string& path, const std::string& text) {
  if (path.empty()) {
    std::cout << text << std::flush;
    return kOk;
  }
  if (std::string err = write_file_atomically(path, text); !err.empty()) {
    print_error(command, err);
    return kBadInput;
  }
  return kOk;
}

namespace {
// The one process-wide flag: a signal handler can reach nothing else.
std::atomic<bool> g_interrupted{false};
// The first signal sets the flag (commands stop and write what they may); a second one ends the
// process at once, with only async-signal-safe calls.
extern "C" void on_signal(int /*sig*/) {
  if (!g_interrupted.exchange(true)) return;
  constexpr char kMessage[] = "ksmc: second interrupt: stopped at once\n";
  [[maybe_unused]] const auto n = ::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
  ::_exit(130);
}
}  // namespace

const std::atomic<bool>* interrupt_flag() { return &g_interrupted; }

void install_interrupt_handler() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

int report_interrupted(std::string_view command, std::string_view what) {
  std::cerr << command << ": interrupted after " << what << "; nothing written\n" << std::flush;
  return kInterrupted;
}

bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) != 0; }

}  // namespace ksmc::cli
