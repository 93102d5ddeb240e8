#pragma once
/// The part of main() that `ksmc` and `ksmc-scene` share: parse the arguments (after the Alchemy
/// flag rewrite), print usage errors in the one message form, then run the chosen command.

#include "cli/common.hpp"

namespace ksmc::cli {

/// The description both executables give the top-level app (`ksmc --help`).
inline constexpr const char* kAppDescription =
    "ksmc: Markov logic networks and knowledge-supervised MCMC for table-top scenes";
/// The version line of `ksmc --version`: the project version and the commit it was built from
/// (`git describe --always --dirty` at configure time, "unknown" outside git).
const char* version_text();

/// Parses argv[1..] into `app` (whose commands set `run`), runs the command and returns its exit
/// code; usage errors give kBadInput, --help and --version kOk.
int run_app(CLI::App& app, Runner& run, int argc, char** argv);

/// The registration of an executable's commands on its top-level app.
using AddCommands = std::function<void(CLI::App& app, Runner& run)>;

/// The whole main() of an executable: makes the top-level app (kAppDescription), registers the
/// commands and runs run_app. The mains themselves then include no CLI11 (its inline code is
/// compiled once, in the command library: docs/startup.md "Build time").
int run_main(const AddCommands& add_commands, int argc, char** argv);

}  // namespace ksmc::cli
