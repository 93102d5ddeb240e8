#include "lsp/protocol.hpp"

#include <cctype>
#include <filesystem>

#include "engine/model/evidence_warnings.hpp"
#include "lsp/server.hpp"
#include "lsp/text.hpp"

namespace ksmc::lsp {

using json = nlohmann::json;

namespace {

bool is_op_char(char c) {
  return std::string_view("^=<>!/*+-@.").find(c) != std::string_view::npos;
}

}  // namespace

Position position_from_json(const json& p) {
  const auto line = p.at("line").get<long long>();
  const auto character = p.at("character").get<long long>();
  if (line < 0 || character < 0) throw RequestError(-32602, "a negative position");
  return Position{static_cast<std::size_t>(line), static_cast<std::size_t>(character)};
}

json position_json(Position p) { return json{{"line", p.line}, {"character", p.character}}; }

const LineIndex& Ranges::index(std::uint32_t file) {
  auto it = lines_.find(file);
  if (it == lines_.end()) it = lines_.emplace(file, LineIndex(analysis_.sources.text(file))).first;
  return it->second;
}

json Ranges::range(std::uint32_t file, std::size_t begin, std::size_t end) {
  const LineIndex& li = index(file);
  return json{{"start", position_json(li.position(begin))},
              {"end", position_json(li.position(end))}};
}

std::string Ranges::uri(std::uint32_t file) const {
  if (file == analysis_.main_file) return doc_.uri;
  return path_to_uri(analysis_.sources.name(file));
}

std::pair<std::size_t, std::size_t> Ranges::token(grammar::SourceLoc loc) const {
  const std::string& text = analysis_.sources.text(loc.file);
  std::size_t line_start = 0;
  for (std::uint32_t l = 1; l < loc.line; ++l) {
    const std::size_t nl = text.find('\n', line_start);
    if (nl == std::string::npos) break;
    line_start = nl + 1;
  }
  const std::size_t b = std::min(text.size(), line_start + (loc.col == 0 ? 0 : loc.col - 1));
  std::size_t e = b;
  if (e < text.size() && is_ident_char(text[e])) {
    while (e < text.size() && is_ident_char(text[e])) ++e;
  } else if (e < text.size() && text[e] == '"') {
    ++e;
    while (e < text.size() && text[e] != '"' && text[e] != '\n') ++e;
    if (e < text.size() && text[e] == '"') ++e;
  } else if (e < text.size() && is_op_char(text[e])) {
    while (e < text.size() && is_op_char(text[e])) ++e;
  } else if (e < text.size() && text[e] != '\n' && text[e] != '\r') {
    ++e;
    while (e < text.size() && (static_cast<unsigned char>(text[e]) & 0xC0) == 0x80) ++e;
  }
  return {b, e};
}

std::map<std::string, json> diagnostics_by_uri(const Document& doc) {
  std::map<std::string, json> out;
  out[doc.uri] = json::array();
  const Analysis& a = *doc.analysis;
  Ranges ranges(a, doc);
  for (const grammar::Diagnostic& d : a.diagnostics) {
    grammar::SourceLoc loc = d.loc;
    if (!loc.valid()) loc = grammar::SourceLoc{a.main_file, 1, 1};
    json related = json::array();
    std::string message = d.message;
    if (doc.kind == DocumentKind::Db && loc.file != a.main_file) {
      // A .db shows the warnings its model gets from this evidence, at the top of the .db with
      // the model's place as related information. The model's errors are one `model-errors`
      // warning on the .db; its other warnings belong to the model's own document.
      if (d.severity == grammar::Severity::Error || !engine::depends_on_evidence(d.warning_name))
        continue;
      const auto [mb, me] = ranges.token(loc);
      related.push_back(
          json{{"location", ranges.location(loc.file, mb, me)}, {"message", "in the model"}});
      message = std::filesystem::path(a.sources.name(loc.file)).filename().string() + ":" +
                std::to_string(loc.line) + ":" + std::to_string(loc.col) + ": " + message;
      loc = grammar::SourceLoc{a.main_file, 1, 1};
    }
    const auto [b, e] = ranges.token(loc);
    json item{{"range", ranges.range(loc.file, b, e)},
              {"severity", d.severity == grammar::Severity::Error ? 1 : 2},
              {"source", "ksmc"},
              {"message", message}};
    if (!d.warning_name.empty()) item["code"] = d.warning_name;
    for (const auto& n : d.notes) {
      if (!n.loc.valid()) {
        item["message"] = item["message"].get<std::string>() + "\nnote: " + n.message;
        continue;
      }
      const auto [nb, ne] = ranges.token(n.loc);
      related.push_back(
          json{{"location", ranges.location(n.loc.file, nb, ne)}, {"message", n.message}});
    }
    if (!related.empty()) item["relatedInformation"] = std::move(related);
    out[ranges.uri(loc.file)].push_back(std::move(item));
  }
  return out;
}

}  // namespace ksmc::lsp
