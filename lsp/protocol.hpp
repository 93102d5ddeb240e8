#pragma once
/// LSP value conversions shared by the server's handlers: positions, ranges, locations,
/// diagnostics.

#include <map>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "lsp/analysis.hpp"
#include "lsp/text.hpp"

namespace ksmc::lsp {

struct Document;

/// A request that cannot be answered; becomes a JSON-RPC error response with `code`.
struct RequestError : std::runtime_error {
  RequestError(int code_, const std::string& message) : std::runtime_error(message), code(code_) {}
  int code;
};

Position position_from_json(const nlohmann::json& p);
nlohmann::json position_json(Position p);

/// LSP ranges and uris for byte ranges in the files of one analysis (a line table per file).
class Ranges {
 public:
  Ranges(const Analysis& analysis, const Document& doc) : analysis_(analysis), doc_(doc) {}
  nlohmann::json range(std::uint32_t file, std::size_t begin, std::size_t end);
  std::string uri(std::uint32_t file) const;
  nlohmann::json location(std::uint32_t file, std::size_t begin, std::size_t end) {
    return nlohmann::json{{"uri", uri(file)}, {"range", range(file, begin, end)}};
  }
  /// The byte range of the token a diagnostic points at.
  std::pair<std::size_t, std::size_t> token(grammar::SourceLoc loc) const;

 private:
  const LineIndex& index(std::uint32_t file);
  const Analysis& analysis_;
  const Document& doc_;
  std::map<std::uint32_t, LineIndex> lines_;
};

/// The document's diagnostics as publishDiagnostics lists, by uri (a .mln: itself and its
/// includes; a .db: itself).
std::map<std::string, nlohmann::json> diagnostics_by_uri(const Document& doc);

}  // namespace ksmc::lsp
