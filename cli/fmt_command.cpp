// `ksmc fmt FILE... [--check] [-i] [--dialect D]`: the canonical layout of .mln and .db files
// (format/format.hpp). Without -i the formatted text goes to stdout; with -i each file that
// changes is replaced atomically; --check writes nothing, prints a unified diff for each file that
// is not formatted and exits 1.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "format/diff.hpp"
#include "format/format.hpp"
#include "grammar/scan.hpp"

namespace ksmc::cli {

namespace {

constexpr const char* kFmtCommand = "ksmc fmt";

struct FmtArgs {
  std::vector<std::string> files;
  bool check = false;
  bool in_place = false;
  std::string dialect = "alchemy";
};

int run_fmt(const FmtArgs& args) {
  if (args.check && args.in_place) {
    print_error(kFmtCommand, "--check and -i exclude each other");
    return kBadInput;
  }
  format::FormatOptions options;
  options.dialect =
      args.dialect == "pracmln" ? grammar::Dialect::Pracmln : grammar::Dialect::Alchemy;
  bool bad_input = false;
  bool unformatted = false;
  std::string out;
  for (const std::string& path : args.files) {
    if (std::string bad = unreadable_file(path); !bad.empty()) {
      print_error(kFmtCommand, bad);
      bad_input = true;
      continue;
    }
    auto text = grammar::detail::read_whole_file(path);
    if (!text) {
      print_error(kFmtCommand, "cannot read " + path);
      bad_input = true;
      continue;
    }
    grammar::SourceManager sources;
    grammar::Diagnostics diags;
    auto formatted =
        format::format_source(path, *text, format::kind_of_path(path), options, sources, diags);
    if (!formatted) {
      print_diagnostics(diags, sources, kFmtCommand);
      bad_input = true;
      continue;
    }
    if (args.check) {
      if (*formatted != *text) {
        unformatted = true;
        out += format::unified_diff(*text, *formatted, path, path + " (formatted)");
      }
    } else if (args.in_place) {
      if (*formatted == *text) continue;
      if (std::string err = write_file_atomically(path, *formatted); !err.empty()) {
        print_error(kFmtCommand, err);
        bad_input = true;
      }
    } else {
      out += *formatted;
    }
  }
  std::cout << out << std::flush;
  if (bad_input) return kBadInput;
  return unformatted ? kCheckFailed : kOk;
}

}  // namespace

void add_fmt_command(CLI::App& app, Runner& run) {
  auto args = std::make_shared<FmtArgs>();
  auto* cmd = app.add_subcommand(
      "fmt", "Lay out .mln and .db files canonically (to stdout, -i in place, --check)");
  cmd->add_option("files", args->files, "The .mln and .db files (.db by extension)")->required();
  cmd->add_flag("--check", args->check,
                "Write nothing; print a diff of every file that is not formatted and exit 1");
  cmd->add_flag("-i,--in-place", args->in_place, "Replace each file by its formatted text");
  cmd->add_option("--dialect", args->dialect,
                  "Precedence of ^ and v used to check the result: alchemy or pracmln")
      ->check(CLI::IsMember({"alchemy", "pracmln"}))
      ->capture_default_str();
  cmd->callback([&run, args] { run = [args] { return run_fmt(*args); }; });
}

}  // namespace ksmc::cli
