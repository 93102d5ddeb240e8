#include "cli/run_app.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/version.hpp"

namespace ksmc::cli {
namespace {

/// Usage errors in the one message form (docs/errors.md): "ksmc infer: error: --method: fast not
/// in {exact,mcsat,gibbs,map}", named by the deepest subcommand given.
std::string usage_error(const CLI::App* app, const CLI::Error& e) {
  std::string name = "ksmc";
  for (const CLI::App* a = app; a != nullptr;) {
    const auto subs = a->get_subcommands();
    a = subs.empty() ? nullptr : subs.front();
    if (a != nullptr) name += " " + a->get_name();
  }
  std::string what = e.what();
  // CLI::PositiveNumber says "Value 0 not in range 0.000000 to 1797...(310 digits).000000".
  if (const auto at = what.find(" not in range 0.000000 to 1797"); at != std::string::npos) {
    what = what.substr(0, at) +
           " is out of range (expected a positive number; bounds such as --max-seconds also "
           "take 0)";
  }
  return name + ": error: " + what + "\nRun '" + name + " --help' for more information.\n";
}

}  // namespace

const char* version_text() { return "ksmc " KSMC_VERSION " (commit " KSMC_GIT_COMMIT ")"; }

int run_app(CLI::App& app, Runner& run, int argc, char** argv) {
  app.require_subcommand(1);
  app.set_version_flag("--version", version_text());
  app.failure_message(usage_error);
  std::vector<std::string> args(argv + 1, argv + argc);
  args = normalize_arguments(std::move(args));
  std::reverse(args.begin(), args.end());  // CLI11 takes them reversed
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? kOk : kBadInput;
  }
  install_interrupt_handler();
  return run ? run() : kBadInput;
}

int run_main(const AddCommands& add_commands, int argc, char** argv) {
  CLI::App app{kAppDescription};
  Runner run;
  add_commands(app, run);
  return run_app(app, run, argc, argv);
}

}  // namespace ksmc::cli
