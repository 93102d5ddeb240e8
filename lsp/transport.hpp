#pragma once
/// JSON-RPC framing of the Language Server Protocol: `Content-Length: N\r\n\r\n` + N bytes.

#include <cstddef>
#include <istream>
#include <string>

namespace ksmc::lsp {

struct ReadResult {
  enum class Status { Message, EndOfInput, Bad };
  Status status = Status::EndOfInput;
  std::string body;   ///< the message (Status::Message)
  std::string error;  ///< what was wrong (Status::Bad); the reader has skipped that header block
};

/// Messages larger than this are refused (Bad) and their body skipped.
constexpr std::size_t kMaxMessageBytes = 64 * 1024 * 1024;

/// Reads one message. Header lines end with "\r\n" (a bare "\n" is accepted); headers other than
/// Content-Length are ignored. A header block without a valid Content-Length is Bad; input that
/// ends inside a message is EndOfInput.
ReadResult read_message(std::istream& in);

/// The framed form of a message body.
std::string frame(const std::string& body);

}  // namespace ksmc::lsp
