#include "lsp/server.hpp"

#include <algorithm>
#include <cctype>
#include <set>

#include "format/format.hpp"
#include "lsp/protocol.hpp"
#include "lsp/text.hpp"

namespace ksmc::lsp {

using json = nlohmann::json;

namespace {

constexpr int kParseError = -32700;
constexpr int kInvalidRequest = -32600;
constexpr int kMethodNotFound = -32601;
constexpr int kInvalidParams = -32602;
constexpr int kInternalError = -32603;
constexpr int kServerNotInitialized = -32002;

json error_response(const json& id, int code, const std::string& message) {
  return json{{"jsonrpc", "2.0"}, {"id", id}, {"error", {{"code", code}, {"message", message}}}};
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

json capabilities() {
  return json{{"textDocumentSync",
               {{"openClose", true}, {"change", 2}, {"save", {{"includeText", false}}}}},
              {"hoverProvider", true},
              {"definitionProvider", true},
              {"referencesProvider", true},
              {"completionProvider", {{"triggerCharacters", {"(", ","}}}},
              {"documentSymbolProvider", true},
              {"documentFormattingProvider", true},
              {"renameProvider", true}};
}

}  // namespace

std::string uri_to_path(const std::string& uri) {
  if (uri.rfind("file://", 0) != 0) return uri;
  std::string rest = uri.substr(7);
  if (std::size_t slash = rest.find('/'); slash != 0 && slash != std::string::npos) {
    rest = rest.substr(slash);  // file://host/path
  }
  std::string out;
  for (std::size_t i = 0; i < rest.size(); ++i) {
    if (rest[i] == '%' && i + 2 < rest.size() && hex_value(rest[i + 1]) >= 0 &&
        hex_value(rest[i + 2]) >= 0) {
      out += static_cast<char>(hex_value(rest[i + 1]) * 16 + hex_value(rest[i + 2]));
      i += 2;
    } else {
      out += rest[i];
    }
  }
  return out;
}

std::string path_to_uri(const std::string& path) {
  static const char* hex = "0123456789ABCDEF";
  std::string out = "file://";
  for (char c : path) {
    auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) != 0 || std::string_view("/-._~").find(c) != std::string_view::npos) {
      out += c;
    } else {
      out += '%';
      out += hex[u >> 4];
      out += hex[u & 15];
    }
  }
  return out;
}

std::vector<json> Server::handle_text(const std::string& body) {
  json message = json::parse(body, nullptr, false);
  if (message.is_discarded()) {
    return {error_response(nullptr, kParseError, "the message is not valid JSON")};
  }
  return handle(message);
}

std::vector<json> Server::handle(const json& message) {
  std::vector<json> out;
  if (!message.is_object()) {
    out.push_back(error_response(nullptr, kInvalidRequest, "a message must be a JSON object"));
    return out;
  }
  const bool has_id = message.contains("id");
  const json id = has_id ? message["id"] : json(nullptr);
  if (has_id && !id.is_number_integer() && !id.is_string() && !id.is_null()) {
    out.push_back(error_response(nullptr, kInvalidRequest, "'id' must be a number or a string"));
    return out;
  }
  auto method_it = message.find("method");
  if (method_it == message.end()) return out;  // a response to a request of ours: none are sent
  if (!method_it->is_string()) {
    if (has_id) out.push_back(error_response(id, kInvalidRequest, "'method' must be a string"));
    return out;
  }
  const std::string method = *method_it;
  const json params = message.contains("params") ? message["params"] : json::object();
  if (!initialized_ && method != "initialize" && method != "exit") {
    if (has_id) out.push_back(error_response(id, kServerNotInitialized, "not initialized yet"));
    return out;
  }
  if (shutdown_ && method != "exit") {
    if (has_id) out.push_back(error_response(id, kInvalidRequest, "the server is shutting down"));
    return out;
  }
  try {
    bool handled = true;
    json result = dispatch(method, params, handled, out);
    if (!has_id) return out;
    if (!handled) {
      out.push_back(error_response(id, kMethodNotFound, "unknown method '" + method + "'"));
    } else {
      out.insert(out.begin(), json{{"jsonrpc", "2.0"}, {"id", id}, {"result", result}});
    }
  } catch (const RequestError& e) {
    if (has_id) out.push_back(error_response(id, e.code, e.what()));
  } catch (const json::exception& e) {
    if (has_id)
      out.push_back(error_response(id, kInvalidParams, std::string("bad params: ") + e.what()));
  } catch (const std::exception& e) {
    if (has_id) out.push_back(error_response(id, kInternalError, e.what()));
  }
  return out;
}

json Server::dispatch(const std::string& method, const json& params, bool& handled,
                      std::vector<json>& out) {
  if (method == "initialize") {
    initialized_ = true;
    if (params.contains("rootUri") && params["rootUri"].is_string()) {
      root_ = uri_to_path(params["rootUri"]);
    }
    if (params.contains("initializationOptions")) configure(params["initializationOptions"]);
    return json{{"capabilities", capabilities()},
                {"serverInfo", {{"name", "ksmc"}, {"version", "0.1.0"}}}};
  }
  if (method == "initialized" || method == "$/cancelRequest" || method == "$/setTrace") {
    return nullptr;
  }
  if (method == "shutdown") {
    shutdown_ = true;
    return nullptr;
  }
  if (method == "exit") {
    exited_ = true;
    return nullptr;
  }
  if (method == "textDocument/didOpen") return open(params, out), nullptr;
  if (method == "textDocument/didChange") return change(params, out), nullptr;
  if (method == "textDocument/didClose") return close(params, out), nullptr;
  if (method == "textDocument/didSave" || method == "workspace/didChangeWatchedFiles" ||
      method == "workspace/didChangeConfiguration") {
    if (method == "workspace/didChangeConfiguration" && params.contains("settings")) {
      configure(params["settings"]);
    }
    for (auto& [uri, doc] : docs_) reanalyze(doc, out);
    return nullptr;
  }
  if (method == "textDocument/hover") return hover(params);
  if (method == "textDocument/definition") return definition(params);
  if (method == "textDocument/references") return references(params);
  if (method == "textDocument/completion") return completion(params);
  if (method == "textDocument/documentSymbol") return document_symbols(params);
  if (method == "textDocument/formatting") return formatting(params);
  if (method == "textDocument/rename") return rename(params);
  handled = false;
  return nullptr;
}

void Server::configure(const json& settings) {
  if (!settings.is_object()) return;
  const json& s = settings.contains("ksmc") ? settings["ksmc"] : settings;
  if (!s.is_object()) return;
  if (s.contains("dialect") && s["dialect"].is_string()) {
    settings_.dialect =
        s["dialect"] == "pracmln" ? grammar::Dialect::Pracmln : grammar::Dialect::Alchemy;
  }
  if (s.contains("model") && s["model"].is_string()) settings_.model = s["model"];
  auto names = [&](const char* key, std::vector<std::string>& out) {
    if (!s.contains(key) || !s[key].is_array()) return;
    out.clear();
    for (const auto& w : s[key]) {
      if (w.is_string()) out.push_back(w);
    }
  };
  names("disabledWarnings", settings_.disabled_warnings);
  names("enabledWarnings", settings_.enabled_warnings);
}

Document* Server::find(const json& params) {
  const std::string uri = params.at("textDocument").at("uri").get<std::string>();
  auto it = docs_.find(uri);
  if (it == docs_.end())
    throw RequestError(kInvalidParams, "the document '" + uri + "' is not open");
  return &it->second;
}

std::vector<const Document*> Server::all_documents() const {
  std::vector<const Document*> out;
  for (const auto& [uri, doc] : docs_) out.push_back(&doc);
  return out;
}

void Server::open(const json& params, std::vector<json>& out) {
  const json& td = params.at("textDocument");
  Document doc;
  doc.uri = td.at("uri").get<std::string>();
  doc.path = uri_to_path(doc.uri);
  doc.text = td.at("text").get<std::string>();
  doc.version = td.value("version", 0LL);
  doc.kind =
      format::kind_of_path(doc.path) == format::FileKind::Db ? DocumentKind::Db : DocumentKind::Mln;
  Document& d = docs_[doc.uri] = std::move(doc);
  reanalyze(d, out);
  if (d.kind == DocumentKind::Mln) reanalyze_dependents(d.path, out);
}

void Server::change(const json& params, std::vector<json>& out) {
  Document* doc = find(params);
  for (const json& c : params.at("contentChanges")) {
    const std::string text = c.at("text").get<std::string>();
    if (c.contains("range")) {
      const json& r = c["range"];
      apply_edit(doc->text, position_from_json(r.at("start")), position_from_json(r.at("end")),
                 text);
    } else {
      doc->text = text;
    }
  }
  doc->version = params.at("textDocument").value("version", doc->version + 1);
  reanalyze(*doc, out);
  if (doc->kind == DocumentKind::Mln) reanalyze_dependents(doc->path, out);
}

void Server::close(const json& params, std::vector<json>& out) {
  Document* doc = find(params);
  for (const std::string& uri : doc->published) {
    out.push_back(json{{"jsonrpc", "2.0"},
                       {"method", "textDocument/publishDiagnostics"},
                       {"params", {{"uri", uri}, {"diagnostics", json::array()}}}});
  }
  const std::string path = doc->path;
  const bool model = doc->kind == DocumentKind::Mln;
  docs_.erase(doc->uri);
  if (model) reanalyze_dependents(path, out);
}

void Server::reanalyze_dependents(const std::string& model_path, std::vector<json>& out) {
  for (auto& [uri, doc] : docs_) {
    if (doc.kind == DocumentKind::Db && doc.analysis && doc.analysis->model_path == model_path) {
      reanalyze(doc, out);
    }
  }
}

void Server::reanalyze(Document& doc, std::vector<json>& out) {
  AnalysisRequest req;
  req.path = doc.path;
  req.text = doc.text;
  req.kind = doc.kind;
  req.dialect = settings_.dialect;
  req.warnings.disabled.insert(settings_.disabled_warnings.begin(),
                               settings_.disabled_warnings.end());
  for (std::string_view name : grammar::kOffByDefaultWarnings) {
    const auto& on = settings_.enabled_warnings;
    if (std::find(on.begin(), on.end(), name) == on.end()) req.warnings.disabled.emplace(name);
  }
  if (doc.kind == DocumentKind::Db) {
    req.model_path = find_model(doc.path, doc.text, settings_.model, root_);
    // A model that was there and is gone (deleted, renamed) is reported, not silently dropped.
    if (req.model_path.empty() && doc.analysis) req.model_path = doc.analysis->model_path;
  }
  req.open_text = [this](const std::string& path) -> std::optional<std::string> {
    for (const auto& [uri, d] : docs_) {
      if (d.path == path) return d.text;
    }
    return std::nullopt;
  };
  doc.analysis = std::make_shared<const Analysis>(analyze(req));
  std::map<std::string, json> by_uri = diagnostics_by_uri(doc);
  for (const std::string& uri : doc.published) {
    if (by_uri.count(uri) == 0) by_uri[uri] = json::array();
  }
  doc.published.clear();
  for (auto& [uri, list] : by_uri) {
    json p{{"uri", uri}, {"diagnostics", std::move(list)}};
    if (uri == doc.uri) p["version"] = doc.version;
    if (!p["diagnostics"].empty()) doc.published.push_back(uri);
    out.push_back(json{{"jsonrpc", "2.0"},
                       {"method", "textDocument/publishDiagnostics"},
                       {"params", std::move(p)}});
  }
}

}  // namespace ksmc::lsp
