#include "engine/model/evidence_warnings.hpp"

#include <map>
#include <set>
#include <string>

#include "fmt/format.h"

namespace ksmc::engine {

namespace {

namespace ast = grammar::ast;

const ast::Formula& strip_quantifiers(const ast::Formula& f) {
  const ast::Formula* g = &f;
  while ((g->kind == ast::Formula::Kind::Forall || g->kind == ast::Formula::Kind::Exists) &&
         !g->children.empty()) {
    g = &g->children.front();
  }
  return *g;
}

void atoms(const ast::Formula& f, std::set<std::string>& out) {
  if (f.kind == ast::Formula::Kind::Atom) out.insert(f.predicate);
  for (const auto& c : f.children) atoms(c, out);
}

std::set<std::string> conclusions(const ast::Formula& formula) {
  const ast::Formula& f = strip_quantifiers(formula);
  std::set<std::string> out;
  if (f.kind == ast::Formula::Kind::Implies && f.children.size() == 2) {
    atoms(f.children[1], out);
  } else {
    atoms(f, out);
  }
  return out;
}

/// The atom `p` of `a => p` or `a => !p`, else nullptr.
const ast::Formula* implied_atom(const ast::Formula& formula) {
  const ast::Formula& f = strip_quantifiers(formula);
  if (f.kind != ast::Formula::Kind::Implies || f.children.size() != 2) return nullptr;
  const ast::Formula* r = &f.children[1];
  if (r->kind == ast::Formula::Kind::Not && r->children.size() == 1) r = &r->children.front();
  return r->kind == ast::Formula::Kind::Atom ? r : nullptr;
}

}  // namespace

void evidence_warnings(const ast::MlnFile& mln, const BuiltModel& built,
                       const std::vector<std::string>& query_names, grammar::Diagnostics& diags) {
  const Model& model = built.model;
  const std::vector<Database>& databases = built.databases;
  if (databases.empty()) return;
  std::set<std::string> with_evidence;
  for (const Database& db : databases) {
    for (const EvidenceAtom& a : db.atoms) with_evidence.insert(model.predicate(a.pred).name);
    for (PredId p : db.declared_closed) with_evidence.insert(model.predicate(p).name);
  }
  const std::set<std::string> queries(query_names.begin(), query_names.end());
  std::set<std::string> used;
  std::map<std::string, int> concluded;  // predicate -> number of formulas concluding it
  for (const ast::Statement& s : mln.statements) {
    if (s.kind != ast::Statement::Kind::Formula) continue;
    atoms(s.formula.formula, used);
    for (const std::string& p : conclusions(s.formula.formula)) ++concluded[p];
  }
  auto open = [&](const std::string& p) {
    return with_evidence.count(p) == 0 && queries.count(p) == 0;
  };
  for (const PredicateInfo& p : model.predicates) {
    if (used.count(p.name) == 0 || concluded.count(p.name) != 0 || !open(p.name)) continue;
    diags.warning("undetermined-predicate", p.decl,
                  fmt::format("nothing makes '{}' true or false: no evidence mentions it and no "
                              "formula concludes it (it appears only in conditions)",
                              p.name));
  }
  for (const ast::Statement& s : mln.statements) {
    if (s.kind != ast::Statement::Kind::Formula) continue;
    const ast::Formula* p = implied_atom(s.formula.formula);
    if (p == nullptr || concluded[p->predicate] != 1 || !open(p->predicate)) continue;
    diags.warning("implication-not-definition", s.formula.loc,
                  fmt::format("'{}' is concluded only by this '=>' and has no evidence: where the "
                              "condition is false its atoms stay open; if the condition defines "
                              "'{}', write '<=>'",
                              p->predicate, p->predicate));
  }
}

}  // namespace ksmc::engine
