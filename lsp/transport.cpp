#include "lsp/transport.hpp"

#include <cctype>
#include <charconv>

namespace ksmc::lsp {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

ReadResult read_message(std::istream& in) {
  ReadResult r;
  bool have_length = false;
  bool bad_length = false;
  std::size_t length = 0;
  bool any_header = false;
  std::string line;
  while (true) {
    if (!std::getline(in, line)) {
      r.status = ReadResult::Status::EndOfInput;
      return r;
    }
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) {
      if (!any_header) continue;  // stray blank lines between messages
      break;
    }
    any_header = true;
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) {
      bad_length = true;
      continue;
    }
    if (lower(line.substr(0, colon)) != "content-length") continue;
    std::size_t p = colon + 1;
    while (p < line.size() && line[p] == ' ') ++p;
    const char* first = line.data() + p;
    const char* last = line.data() + line.size();
    auto [end, ec] = std::from_chars(first, last, length);
    have_length = ec == std::errc() && end == last && first != last;
    bad_length = bad_length || !have_length;
  }
  if (!have_length || bad_length) {
    r.status = ReadResult::Status::Bad;
    r.error = "a message header without a valid Content-Length";
    return r;
  }
  if (length > kMaxMessageBytes) {
    in.ignore(static_cast<std::streamsize>(length));
    r.status = in ? ReadResult::Status::Bad : ReadResult::Status::EndOfInput;
    r.error = "a message of " + std::to_string(length) + " bytes (more than the limit)";
    return r;
  }
  r.body.resize(length);
  in.read(r.body.data(), static_cast<std::streamsize>(length));
  if (static_cast<std::size_t>(in.gcount()) != length) {
    r.status = ReadResult::Status::EndOfInput;
    r.body.clear();
    return r;
  }
  r.status = ReadResult::Status::Message;
  return r;
}

std::string frame(const std::string& body) {
  return "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
}

}  // namespace ksmc::lsp
