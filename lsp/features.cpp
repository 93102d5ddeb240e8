// The request handlers of the language server: hover, definition, references, completion,
// document symbols, formatting, rename (docs/editing.md lists what each answers).
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>
#include <tuple>

#include "format/format.hpp"
#include "lsp/protocol.hpp"
#include "lsp/server.hpp"

namespace ksmc::lsp {

using json = nlohmann::json;

namespace {

using Kind = Occurrence::Kind;

/// Predicates, types and constants are separate name spaces.
int name_space(Kind k) {
  switch (k) {
    case Kind::PredicateDecl:
    case Kind::Predicate:
      return 0;
    case Kind::Type:
    case Kind::TypeDecl:
      return 1;
    default:
      return 2;
  }
}

bool is_decl(Kind k) {
  return k == Kind::PredicateDecl || k == Kind::TypeDecl || k == Kind::ConstantDecl;
}

const Occurrence* occurrence_at(const Analysis& a, std::size_t offset) {
  for (const Occurrence& o : a.occurrences) {
    if (o.file == a.main_file && o.begin <= offset && offset <= o.end) return &o;
  }
  return nullptr;
}

std::string number(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

std::size_t cursor(const Document& doc, const json& params) {
  return LineIndex(doc.text).offset(position_from_json(params.at("position")));
}

bool valid_name(const std::string& s) {
  if (s.empty() || (std::isalpha(static_cast<unsigned char>(s[0])) == 0 && s[0] != '_'))
    return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
  });
}

/// Every occurrence of a name (in one name space) in every open document, as (uri, range),
/// without duplicates (a model is indexed by itself and by each .db that uses it).
std::vector<std::pair<std::string, json>> all_occurrences(const std::vector<const Document*>& docs,
                                                          const Occurrence& of, bool decls) {
  std::vector<std::pair<std::string, json>> out;
  std::set<std::tuple<std::string, std::size_t, std::size_t>> seen;
  for (const Document* d : docs) {
    if (!d->analysis) continue;
    Ranges ranges(*d->analysis, *d);
    for (const Occurrence& o : d->analysis->occurrences) {
      if (o.name != of.name || name_space(o.kind) != name_space(of.kind)) continue;
      if (!decls && is_decl(o.kind)) continue;
      std::string uri = ranges.uri(o.file);
      if (!seen.emplace(uri, o.begin, o.end).second) continue;
      out.emplace_back(std::move(uri), ranges.range(o.file, o.begin, o.end));
    }
  }
  return out;
}

}  // namespace

json Server::hover(const json& params) {
  Document* doc = find(params);
  const Analysis& a = *doc->analysis;
  const std::size_t at = cursor(*doc, params);
  Ranges ranges(a, *doc);
  std::string text;
  json range;
  if (const Occurrence* o = occurrence_at(a, at)) {
    range = ranges.range(o->file, o->begin, o->end);
    switch (name_space(o->kind)) {
      case 0: {
        auto it = a.predicate_signatures.find(o->name);
        text = it != a.predicate_signatures.end() ? "```mln\n" + it->second + "\n```\npredicate"
                                                  : "predicate `" + o->name + "` (not declared)";
        std::size_t uses = 0;
        for (const Occurrence& x : a.occurrences)
          uses += x.kind == Kind::Predicate && x.name == o->name;
        text += ", " + std::to_string(uses) + (uses == 1 ? " use" : " uses");
        break;
      }
      case 1: {
        auto it = a.type_sizes.find(o->name);
        text = "type `" + o->name + "`" +
               (it != a.type_sizes.end() ? ": " + std::to_string(it->second) + " constants" : "");
        break;
      }
      default: {
        auto it = a.constant_types.find(o->name);
        text = "constant `" + o->name + "`";
        if (it == a.constant_types.end() || it->second.empty()) {
          text += " (type unknown until the model builds)";
        } else {
          text += it->second.size() == 1 ? ": type " : ": types ";
          for (std::size_t i = 0; i < it->second.size(); ++i) {
            text += (i > 0 ? ", " : "") + it->second[i];
          }
        }
      }
    }
  } else {
    for (const FormulaInfo& f : a.formulas) {
      if (f.file != a.main_file || at < f.begin || at > f.end) continue;
      range = ranges.range(f.file, f.begin, f.end);
      text = "```mln\n" + f.text + "\n```\n";
      if (f.hard) {
        text += "hard formula";
      } else if (f.copies > 0) {
        const double p = 1.0 / (1.0 + std::exp(-f.weight));
        text += "weight " + number(f.weight) + ": probability e^w/(1+e^w) = " + number(p) +
                (f.has_weight ? "" : " (no weight given; learned, 0 until then)");
      } else {
        text += "soft formula";
      }
      if (f.copies > 0) {
        text += "; " + std::to_string(f.clauses) + (f.clauses == 1 ? " clause" : " clauses");
        if (f.copies > 1)
          text += " over " + std::to_string(f.copies) + " copies (+ and * expansion)";
      } else {
        text += " (clauses are counted once the model has no errors)";
      }
      break;
    }
  }
  if (text.empty()) return nullptr;
  return json{{"contents", {{"kind", "markdown"}, {"value", text}}}, {"range", range}};
}

json Server::definition(const json& params) {
  Document* doc = find(params);
  const Analysis& a = *doc->analysis;
  const Occurrence* o = occurrence_at(a, cursor(*doc, params));
  if (o == nullptr) return nullptr;
  Ranges ranges(a, *doc);
  const Occurrence* first = nullptr;
  for (const Occurrence& x : a.occurrences) {
    if (x.name != o->name || name_space(x.kind) != name_space(o->kind)) continue;
    if (is_decl(x.kind)) return ranges.location(x.file, x.begin, x.end);
    if (first == nullptr && (x.file != a.main_file || x.begin != o->begin)) first = &x;
  }
  // A type or constant that no declaration names: where it first occurs.
  if (first != nullptr && name_space(o->kind) != 0) {
    return ranges.location(first->file, first->begin, first->end);
  }
  return nullptr;
}

json Server::references(const json& params) {
  Document* doc = find(params);
  const Occurrence* o = occurrence_at(*doc->analysis, cursor(*doc, params));
  if (o == nullptr) return json::array();
  bool decls = true;
  if (params.contains("context")) decls = params["context"].value("includeDeclaration", true);
  json out = json::array();
  for (auto& [uri, range] : all_occurrences(all_documents(), *o, decls)) {
    out.push_back(json{{"uri", uri}, {"range", range}});
  }
  return out;
}

json Server::completion(const json& params) {
  find(params);  // the document must be open
  constexpr std::size_t kMaxItems = 1000;
  std::map<std::string, json> items;  // by label: sorted, without duplicates
  bool incomplete = false;
  auto add = [&](const std::string& label, int kind, const std::string& detail) {
    if (items.size() >= kMaxItems && items.count(label) == 0) {
      incomplete = true;
      return;
    }
    items.emplace(label, json{{"label", label}, {"kind", kind}, {"detail", detail}});
  };
  for (const char* kw : {"EXIST", "FORALL", "v", "#include"}) add(kw, 14, "keyword");
  for (const Document* d : all_documents()) {
    if (!d->analysis) continue;
    for (const auto& [name, sig] : d->analysis->predicate_signatures) add(name, 3, sig);
    for (const auto& [name, size] : d->analysis->type_sizes) {
      add(name, 7, "type, " + std::to_string(size) + " constants");
    }
  }
  for (const Document* d : all_documents()) {
    if (!d->analysis) continue;
    for (const auto& [name, types] : d->analysis->constant_types) {
      std::string detail = "constant";
      for (std::size_t i = 0; i < types.size(); ++i) detail += (i > 0 ? ", " : ": ") + types[i];
      add(name, 21, detail);
    }
  }
  json list = json::array();
  for (auto& [label, item] : items) list.push_back(std::move(item));
  return json{{"isIncomplete", incomplete}, {"items", std::move(list)}};
}

json Server::document_symbols(const json& params) {
  Document* doc = find(params);
  const Analysis& a = *doc->analysis;
  Ranges ranges(a, *doc);
  json out = json::array();
  for (const SymbolInfo& s : a.symbols) {
    if (s.file != a.main_file) continue;
    const int kind = s.kind == SymbolInfo::Kind::Predicate ? 12
                     : s.kind == SymbolInfo::Kind::Domain  ? 10
                                                           : 7;
    out.push_back(json{{"name", s.name.empty() ? "?" : s.name},
                       {"detail", s.detail},
                       {"kind", kind},
                       {"range", ranges.range(s.file, s.begin, s.end)},
                       {"selectionRange", ranges.range(s.file, s.name_begin, s.name_end)}});
  }
  return out;
}

json Server::formatting(const json& params) {
  Document* doc = find(params);
  grammar::SourceManager sources;
  grammar::Diagnostics diags;
  format::FormatOptions options;
  options.dialect = settings_.dialect;
  const auto kind = doc->kind == DocumentKind::Db ? format::FileKind::Db : format::FileKind::Mln;
  auto formatted = format::format_source(doc->path, doc->text, kind, options, sources, diags);
  // A file with errors is not formatted (the diagnostics say why).
  if (!formatted || *formatted == doc->text) return json::array();
  const LineIndex li(doc->text);
  json range{{"start", position_json({0, 0})},
             {"end", position_json(li.position(doc->text.size()))}};
  return json::array({json{{"range", range}, {"newText", *formatted}}});
}

json Server::rename(const json& params) {
  Document* doc = find(params);
  const Occurrence* o = occurrence_at(*doc->analysis, cursor(*doc, params));
  if (o == nullptr || name_space(o->kind) != 0) {
    throw RequestError(-32602, "only a predicate can be renamed; put the cursor on its name");
  }
  const std::string new_name = params.at("newName").get<std::string>();
  if (!valid_name(new_name)) {
    throw RequestError(-32602, "'" + new_name + "' is not a predicate name");
  }
  for (const Document* d : all_documents()) {
    if (d->analysis && d->analysis->predicate_signatures.count(new_name) != 0 &&
        new_name != o->name) {
      throw RequestError(-32602, "a predicate '" + new_name + "' exists already");
    }
  }
  json changes = json::object();
  for (auto& [uri, range] : all_occurrences(all_documents(), *o, true)) {
    changes[uri].push_back(json{{"range", range}, {"newText", new_name}});
  }
  return json{{"changes", changes}};
}

}  // namespace ksmc::lsp
