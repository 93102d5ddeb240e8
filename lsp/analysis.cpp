#include "lsp/analysis.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/model/builder.hpp"
#include "engine/model/evidence_warnings.hpp"
#include "engine/model/model_text.hpp"
#include "engine/model/normal_form.hpp"
#include "grammar/scan.hpp"
#include "lsp/text.hpp"

namespace ksmc::lsp {

namespace {

namespace fs = std::filesystem;
namespace ast = grammar::ast;

/// Converts locations to byte offsets, one line table per file (built on first use).
class Offsets {
 public:
  explicit Offsets(const grammar::SourceManager& sources) : sources_(sources) {}
  std::size_t of(grammar::SourceLoc loc) {
    const auto& starts = lines(loc.file);
    const std::size_t line =
        std::min<std::size_t>(loc.line == 0 ? 0 : loc.line - 1, starts.size() - 1);
    return std::min(starts[line] + (loc.col == 0 ? 0 : loc.col - 1),
                    sources_.text(loc.file).size());
  }

 private:
  const std::vector<std::size_t>& lines(std::uint32_t file) {
    auto [it, fresh] = table_.try_emplace(file);
    if (fresh) {
      const std::string& t = sources_.text(file);
      it->second.push_back(0);
      for (std::size_t i = 0; i < t.size(); ++i) {
        if (t[i] == '\n') it->second.push_back(i + 1);
      }
    }
    return it->second;
  }
  const grammar::SourceManager& sources_;
  std::map<std::uint32_t, std::vector<std::size_t>> table_;
};

/// The first whole-word `name` at or after `from` on the same line (npos if none).
std::size_t find_name(const std::string& text, std::size_t from, const std::string& name) {
  std::size_t pos = from;
  while (true) {
    pos = text.find(name, pos);
    const std::size_t nl = text.find('\n', from);
    if (pos == std::string::npos || (nl != std::string::npos && pos > nl)) return std::string::npos;
    const bool left = pos == 0 || !is_ident_char(text[pos - 1]);
    const bool right = pos + name.size() >= text.size() || !is_ident_char(text[pos + name.size()]);
    if (left && right) return pos;
    ++pos;
  }
}

struct Indexer {
  const grammar::SourceManager& sources;
  Offsets offsets;
  std::vector<Occurrence>& out;

  void add(Occurrence::Kind kind, const std::string& name, grammar::SourceLoc loc,
           bool quoted = false) {
    if (!loc.valid() || name.empty()) return;
    const std::size_t at = offsets.of(loc);
    const std::string& text = sources.text(loc.file);
    std::size_t begin = at, end = at;
    if (quoted) {
      begin = text.find('"', at);
      if (begin == std::string::npos) return;
      end = std::min(text.size(), begin + name.size() + 2);
    } else {
      begin = find_name(text, at, name);
      if (begin == std::string::npos) return;
      end = begin + name.size();
    }
    out.push_back(Occurrence{kind, name, loc.file, begin, end});
  }
  void term(const ast::Term& t) {
    if (t.kind == ast::Term::Kind::Constant)
      add(Occurrence::Kind::Constant, t.name, t.loc, t.quoted);
    for (const auto& a : t.args) term(a);
  }
  void formula(const ast::Formula& f) {
    if (f.kind == ast::Formula::Kind::Atom) add(Occurrence::Kind::Predicate, f.predicate, f.loc);
    for (const auto& a : f.args) term(a);
    for (const auto& c : f.children) formula(c);
  }
  void domain(const ast::DomainDecl& d) {
    add(Occurrence::Kind::TypeDecl, d.type, d.loc);
    for (const auto& c : d.constants) {
      add(Occurrence::Kind::ConstantDecl, c.name, c.loc, c.quoted);
    }
  }
};

std::string signature(const ast::PredicateDecl& p) {
  std::string s = (p.closed_world ? "*" : "") + p.name + "(";
  for (std::size_t i = 0; i < p.args.size(); ++i) {
    if (i > 0) s += ", ";
    s += p.args[i].type;
    if (p.args[i].marker == ast::ArgDecl::Marker::ExactlyOne) s += '!';
    if (p.args[i].marker == ast::ArgDecl::Marker::AtMostOne) s += '?';
  }
  return s + ")";
}

std::optional<std::string> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Statement ranges of a model file, for the formula symbols and hovers.
std::vector<grammar::detail::StatementRange> mln_statements(const std::string& text) {
  std::vector<grammar::detail::ScanError> ignored;
  return grammar::detail::split_mln_statements(grammar::detail::blank_comments(text, ignored));
}

void index_model(Analysis& a, const ast::MlnFile& mln, Indexer& ix,
                 const engine::BuiltModel* built) {
  // Model formulas by source statement (several after + and * expansion).
  std::map<std::uint32_t, std::vector<const engine::WeightedFormula*>> by_source;
  if (built != nullptr) {
    for (const auto& wf : built->model.formulas) by_source[wf.source_index].push_back(&wf);
  }
  std::map<std::uint32_t, std::vector<grammar::detail::StatementRange>> ranges;
  auto statement_end = [&](std::uint32_t file, std::size_t begin) {
    auto [it, fresh] = ranges.try_emplace(file);
    if (fresh) it->second = mln_statements(a.sources.text(file));
    for (const auto& r : it->second) {
      if (r.begin <= begin && begin < r.end) return r.end;
    }
    return begin;
  };
  std::uint32_t formula_index = 0;
  for (const ast::Statement& s : mln.statements) {
    switch (s.kind) {
      case ast::Statement::Kind::Domain: {
        ix.domain(s.domain);
        const std::size_t b = ix.offsets.of(s.domain.loc);
        SymbolInfo sym{
            SymbolInfo::Kind::Domain,
            s.domain.type,
            std::to_string(s.domain.is_range ? s.domain.range_end - s.domain.range_begin + 1
                                             : static_cast<long long>(s.domain.constants.size())) +
                " constants",
            s.domain.loc.file,
            b,
            statement_end(s.domain.loc.file, b),
            b,
            b + s.domain.type.size()};
        a.symbols.push_back(sym);
        break;
      }
      case ast::Statement::Kind::Predicate: {
        const auto& p = s.predicate;
        const std::size_t before = ix.out.size();
        ix.add(Occurrence::Kind::PredicateDecl, p.name, p.loc);
        for (const auto& arg : p.args) ix.add(Occurrence::Kind::Type, arg.type, arg.loc);
        a.predicate_signatures.emplace(p.name, signature(p));
        const std::size_t b = ix.offsets.of(p.loc);
        SymbolInfo sym{SymbolInfo::Kind::Predicate,
                       p.name,
                       signature(p),
                       p.loc.file,
                       b,
                       statement_end(p.loc.file, b),
                       b,
                       b};
        if (ix.out.size() > before) {
          sym.name_begin = ix.out[before].begin;
          sym.name_end = ix.out[before].end;
        }
        a.symbols.push_back(sym);
        break;
      }
      case ast::Statement::Kind::Function:
        break;
      case ast::Statement::Kind::Formula: {
        ix.formula(s.formula.formula);
        const std::size_t b = ix.offsets.of(s.formula.loc);
        FormulaInfo fi;
        fi.file = s.formula.loc.file;
        fi.begin = b;
        fi.end = statement_end(fi.file, b);
        fi.hard = s.formula.hard;
        fi.has_weight = s.formula.has_weight;
        fi.text = a.sources.text(fi.file).substr(b, fi.end - b);
        if (auto it = by_source.find(formula_index); it != by_source.end()) {
          fi.copies = it->second.size();
          fi.weight = it->second.front()->weight;
          fi.hard = it->second.front()->hard;
          for (const auto* wf : it->second) fi.clauses += engine::to_cnf(wf->formula).size();
          fi.text = engine::print_formula(built->model, *it->second.front());
        }
        ++formula_index;
        std::string name = fi.text.size() > 60 ? fi.text.substr(0, 57) + "..." : fi.text;
        std::string detail = fi.hard                ? "hard"
                             : s.formula.has_weight ? "weight " + s.formula.weight_text
                                                    : "no weight";
        a.symbols.push_back(
            SymbolInfo{SymbolInfo::Kind::Formula, name, detail, fi.file, b, fi.end, b, fi.end});
        a.formulas.push_back(std::move(fi));
        break;
      }
    }
  }
}

void index_evidence(Analysis& a, const ast::DbFile& db, Indexer& ix) {
  for (const ast::Database& d : db.databases) {
    for (const auto& dom : d.domains) {
      ix.domain(dom);
      const std::size_t b = ix.offsets.of(dom.loc);
      a.symbols.push_back(SymbolInfo{SymbolInfo::Kind::Domain, dom.type,
                                     std::to_string(dom.constants.size()) + " constants",
                                     dom.loc.file, b, b + dom.type.size(), b, b + dom.type.size()});
    }
    for (const auto& atom : d.atoms) {
      ix.add(Occurrence::Kind::Predicate, atom.predicate, atom.loc);
      for (const auto& t : atom.args) ix.term(t);
      if (atom.is_function) ix.term(atom.function_value);
    }
  }
}

void fill_types(Analysis& a, const engine::Model& m) {
  for (const auto& t : m.types) {
    a.type_sizes[t.name] = t.domain.size();
    for (engine::ConstId c : t.domain) a.constant_types[m.constants.name(c)].push_back(t.name);
  }
}

void fill_types(Analysis& a, const std::vector<const ast::DomainDecl*>& domains) {
  for (const auto* d : domains) {
    a.type_sizes[d->type] += d->is_range
                                 ? static_cast<std::size_t>(d->range_end - d->range_begin + 1)
                                 : d->constants.size();
    for (const auto& c : d->constants) a.constant_types[c.name].push_back(d->type);
  }
}

}  // namespace

std::string find_model(const std::string& db_path, const std::string& db_text,
                       const std::string& setting, const std::string& root) {
  const fs::path dir = fs::path(db_path).parent_path();
  std::istringstream lines(db_text);
  std::string line;
  while (std::getline(lines, line)) {
    std::size_t p = line.find_first_not_of(" \t");
    if (p == std::string::npos || line.compare(p, 2, "//") != 0) continue;
    p = line.find_first_not_of(" \t", p + 2);
    if (p == std::string::npos || line.compare(p, 6, "model:") != 0) continue;
    std::string name = line.substr(p + 6);
    while (!name.empty() && std::isspace(static_cast<unsigned char>(name.back()))) name.pop_back();
    name.erase(0, name.find_first_not_of(" \t"));
    if (!name.empty()) return (dir / name).lexically_normal().string();
  }
  fs::path stem = fs::path(db_path).replace_extension(".mln");
  std::error_code ec;
  if (fs::is_regular_file(stem, ec)) return stem.string();
  if (!setting.empty()) {
    fs::path p(setting);
    return (p.is_absolute() ? p : fs::path(root) / p).lexically_normal().string();
  }
  return {};
}

Analysis analyze(const AnalysisRequest& request) {
  Analysis a;
  grammar::Diagnostics diags(request.warnings, 500);
  grammar::ParseOptions po;
  po.dialect = request.dialect;
  std::optional<ast::MlnFile> mln;
  std::optional<ast::DbFile> db;
  bool model_ok = true;
  if (request.kind == DocumentKind::Mln) {
    mln = grammar::parse_mln_text(request.path, request.text, a.sources, diags, po);
    a.main_file = 0;
  } else {
    a.model_path = request.model_path;
    bool model_read = false;
    if (!request.model_path.empty()) {
      std::optional<std::string> text =
          request.open_text ? request.open_text(request.model_path) : std::nullopt;
      if (!text) text = read_file(request.model_path);
      if (text) {
        grammar::Diagnostics model_diags(request.warnings);
        mln = grammar::parse_mln_text(request.model_path, *text, a.sources, model_diags, po);
        model_ok = !model_diags.has_errors();
        model_read = true;
      }
    }
    a.main_file = static_cast<std::uint32_t>(a.sources.size());
    db = grammar::parse_db_text(request.path, request.text, a.sources, diags);
    if (!request.model_path.empty() && !model_read) {
      diags.error(a.sources.locate(a.main_file, 0),
                  "cannot read the model '" + request.model_path +
                      "' of this evidence; only its syntax is checked");
    } else if (!model_ok) {
      diags.warning("model-errors", a.sources.locate(a.main_file, 0),
                    "the model '" + a.model_path +
                        "' has errors; the evidence is checked against it once it has none");
    }
  }
  std::optional<engine::BuiltModel> built;
  if (!diags.has_errors() && model_ok && mln) {
    std::vector<ast::DbFile> evidence;
    if (db) evidence.push_back(*db);
    built = engine::build_model(*mln, evidence, diags);
    // With a .db: undetermined-predicate and implication-not-definition.
    if (built) engine::evidence_warnings(*mln, *built, {}, diags);
  }
  a.model_built = built.has_value();
  Indexer ix{a.sources, Offsets(a.sources), a.occurrences};
  if (mln) index_model(a, *mln, ix, built ? &*built : nullptr);
  if (db) index_evidence(a, *db, ix);
  if (built) {
    fill_types(a, built->model);
  } else {
    std::vector<const ast::DomainDecl*> domains;
    if (mln) {
      for (const auto& s : mln->statements) {
        if (s.kind == ast::Statement::Kind::Domain) domains.push_back(&s.domain);
      }
    }
    if (db) {
      for (const auto& d : db->databases) {
        for (const auto& dom : d.domains) domains.push_back(&dom);
      }
    }
    fill_types(a, domains);
  }
  for (auto& [name, types] : a.constant_types) {
    std::sort(types.begin(), types.end());
    types.erase(std::unique(types.begin(), types.end()), types.end());
  }
  std::sort(a.occurrences.begin(), a.occurrences.end(),
            [](const Occurrence& x, const Occurrence& y) {
              return std::tie(x.file, x.begin) < std::tie(y.file, y.begin);
            });
  a.diagnostics = diags.sorted();
  return a;
}

}  // namespace ksmc::lsp
