#include "cli/common.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>

namespace ksmc::cli {

grammar::WarningOptions WarningFlags::options() const {
  grammar::WarningOptions w;
  w.all_off = quiet;
  w.disabled.insert(disabled.begin(), disabled.end());
  w.errors = as_errors;
  return w;
}

void add_warning_flags(CLI::App& cmd, WarningFlags& flags) {
  cmd.add_flag("-w,--no-warnings", flags.quiet, "Do not print warnings");
  cmd.add_option("--Wno", flags.disabled,
                 "Switch off one warning by name (e.g. mixed-and-or, unused-predicate, "
                 "single-variable); repeatable");
  cmd.add_flag("--Werror", flags.as_errors, "Treat warnings as errors");
}

void print_diagnostics(const grammar::Diagnostics& diags, const grammar::SourceManager& sources) {
  std::string text = diags.render(sources);
  if (!text.empty()) std::cerr << text << std::flush;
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

namespace {
// The one process-wide flag: a signal handler can reach nothing else.
std::atomic<bool> g_interrupted{false};
extern "C" void on_signal(int /*sig*/) { g_interrupted.store(true); }
}  // namespace

const std::atomic<bool>* interrupt_flag() { return &g_interrupted; }

void install_interrupt_handler() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) != 0; }

}  // namespace ksmc::cli
