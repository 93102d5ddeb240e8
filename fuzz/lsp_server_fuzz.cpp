// libFuzzer target for the language server's message reader and handlers: the input is a byte
// stream as a client would write it to `ksmc lsp` (framed JSON-RPC messages, or garbage). The
// reader must never crash or hang, and the server must answer every message it reads without
// throwing.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "lsp/server.hpp"
#include "lsp/transport.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  ksmc::lsp::Server server;
  // Every message read consumes input, so this ends; the bound only keeps a run short.
  for (int i = 0; i < 1000 && !server.exited(); ++i) {
    ksmc::lsp::ReadResult r = ksmc::lsp::read_message(in);
    if (r.status == ksmc::lsp::ReadResult::Status::EndOfInput) break;
    if (r.status == ksmc::lsp::ReadResult::Status::Message) server.handle_text(r.body);
  }
  return 0;
}
