// `ksmc lsp`: the language server (lsp/server.hpp) on stdin/stdout, JSON-RPC with Content-Length
// framing. Messages that cannot be read are reported on stderr and skipped.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "lsp/server.hpp"
#include "lsp/transport.hpp"

namespace ksmc::cli {

namespace {

constexpr const char* kLspCommand = "ksmc lsp";

int run_lsp() {
  lsp::Server server;
  while (!server.exited()) {
    lsp::ReadResult r = lsp::read_message(std::cin);
    if (r.status == lsp::ReadResult::Status::EndOfInput) break;
    if (r.status == lsp::ReadResult::Status::Bad) {
      print_error(kLspCommand, r.error + "; skipped");
      continue;
    }
    for (const auto& reply : server.handle_text(r.body)) {
      std::cout << lsp::frame(reply.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
    }
    std::cout.flush();
  }
  return server.exit_code();
}

}  // namespace

void add_lsp_command(CLI::App& app, Runner& run) {
  auto* cmd = app.add_subcommand(
      "lsp", "Language server for .mln and .db files on stdin/stdout (docs/editing.md)");
  cmd->callback([&run] { run = [] { return run_lsp(); }; });
}

}  // namespace ksmc::cli
