#pragma once
/// The language server's state and message handling, without I/O: handle() takes one decoded
/// JSON-RPC message and returns the messages to send (responses, notifications).
/// cli/lsp_command.cpp runs it on stdin/stdout; tests and the fuzzer call it directly.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lsp/analysis.hpp"

namespace ksmc::lsp {

/// One open document.
struct Document {
  std::string uri;
  std::string path;
  std::string text;
  long long version = 0;
  DocumentKind kind = DocumentKind::Mln;
  std::shared_ptr<const Analysis> analysis;
  /// uris this document published diagnostics for (itself, its includes), to clear them.
  std::vector<std::string> published;
};

/// Settings from initializationOptions or workspace/didChangeConfiguration (`ksmc` section):
/// {"dialect": "alchemy"|"pracmln", "model": "FILE.mln", "disabledWarnings": [names],
/// "enabledWarnings": [names of warnings that are off by default]}.
struct Settings {
  grammar::Dialect dialect = grammar::Dialect::Alchemy;
  std::string model;
  std::vector<std::string> disabled_warnings;
  std::vector<std::string> enabled_warnings;
};

class Server {
 public:
  /// Handles one message (already parsed JSON). Never throws: a bad message gets an error
  /// response when it has an id, and is dropped otherwise.
  std::vector<nlohmann::json> handle(const nlohmann::json& message);
  /// Handles one message body as text (invalid JSON gets a parse error response).
  std::vector<nlohmann::json> handle_text(const std::string& body);

  /// True once `exit` was received; exit_code() is then 0 after `shutdown`, else 1.
  [[nodiscard]] bool exited() const { return exited_; }
  [[nodiscard]] int exit_code() const { return shutdown_ ? 0 : 1; }

 private:
  using json = nlohmann::json;
  json dispatch(const std::string& method, const json& params, bool& handled,
                std::vector<json>& out);
  void open(const json& params, std::vector<json>& out);
  void change(const json& params, std::vector<json>& out);
  void close(const json& params, std::vector<json>& out);
  void reanalyze(Document& doc, std::vector<json>& out);
  void reanalyze_dependents(const std::string& model_path, std::vector<json>& out);
  void configure(const json& settings);

  json hover(const json& params);
  json definition(const json& params);
  json references(const json& params);
  json completion(const json& params);
  json document_symbols(const json& params);
  json formatting(const json& params);
  json rename(const json& params);

  Document* find(const json& params);
  /// Every open document's analysis paired with its document (for cross-file lookups).
  std::vector<const Document*> all_documents() const;

  std::map<std::string, Document> docs_;  ///< by uri
  Settings settings_;
  std::string root_;
  bool initialized_ = false;
  bool shutdown_ = false;
  bool exited_ = false;
};

/// `file:///a%20b/c.mln` <-> `/a b/c.mln` (other schemes: the uri itself as the name).
std::string uri_to_path(const std::string& uri);
std::string path_to_uri(const std::string& path);

}  // namespace ksmc::lsp
