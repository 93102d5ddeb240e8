// build_model: declarations, then formulas (types and constants), then evidence (domains grow,
// Alchemy semantics), then `*`/`+` expansion over the final domains; and resolve_query.
#include "engine/model/builder.hpp"

#include <algorithm>

#include "engine/model/builder_internal.hpp"
#include "fmt/format.h"

namespace ksmc::engine {

using detail::BuildContext;
namespace ast = grammar::ast;
using grammar::Diagnostic;

std::optional<BuiltModel> build_model(const ast::MlnFile& mln,
                                      const std::vector<ast::DbFile>& evidence,
                                      grammar::Diagnostics& diags, const BuildOptions& options) {
  return build_model_fed(
      mln,
      [&](const grammar::DbPieceSink& sink) {
        for (const ast::DbFile& file : evidence) {
          for (const ast::Database& db : file.databases) {
            sink(grammar::DbPiece{db, true, true, db.atoms.size()});
          }
        }
        return true;
      },
      diags, options);
}

std::optional<BuiltModel> build_model_fed(const ast::MlnFile& mln, const EvidenceFeed& evidence,
                                          grammar::Diagnostics& diags,
                                          const BuildOptions& options) {
  const std::size_t errors_before = diags.error_count();
  BuildContext ctx(diags, options);

  // Declarations first, so formulas may use predicates declared after them.
  for (const ast::Statement& s : mln.statements) {
    switch (s.kind) {
      case ast::Statement::Kind::Domain:
        detail::add_domain(ctx, s.domain);
        break;
      case ast::Statement::Kind::Predicate:
        detail::add_predicate(ctx, s.predicate);
        break;
      case ast::Statement::Kind::Function:
        detail::add_function(ctx, s.function);
        break;
      case ast::Statement::Kind::Formula:
        break;
    }
  }

  std::vector<detail::PendingFormula> pending;
  pending.reserve(mln.statements.size());
  std::uint32_t source_index = 0;
  // ProbCog/pracmln `P(F) = p`: the statement and the source index of the formula F.
  std::vector<std::pair<const ast::FormulaDecl*, std::uint32_t>> constraints;
  std::vector<const ast::FormulaDecl*> formula_decls;
  for (const ast::Statement& s : mln.statements) {
    if (s.kind != ast::Statement::Kind::Formula) continue;
    if (s.formula.probability_constraint) {
      constraints.emplace_back(&s.formula, 0);
      continue;
    }
    formula_decls.push_back(&s.formula);
    auto f = detail::build_formula(ctx, s.formula, source_index++);
    if (f) pending.push_back(std::move(*f));
  }
  for (auto& constraint : constraints) {
    const ast::FormulaDecl* decl = constraint.first;
    std::uint32_t& index = constraint.second;
    // ProbCog: the formula of the model written the same way (here: the same syntax tree).
    auto same =
        std::find_if(formula_decls.begin(), formula_decls.end(),
                     [&](const ast::FormulaDecl* f) { return f->formula == decl->formula; });
    if (same == formula_decls.end()) {
      diags.error(decl->loc,
                  "the formula of this probability constraint is not a formula of the "
                  "model; write it also as a formula with a weight (e.g. '0 F'), "
                  "whose weight is then fitted");
      continue;
    }
    index = static_cast<std::uint32_t>(same - formula_decls.begin());
    if ((*same)->hard) {
      Diagnostic& d = diags.error(decl->loc, "a probability constraint on a hard formula");
      d.notes.push_back({(*same)->loc, "the formula is hard here"});
    }
  }

  BuiltModel out;
  std::optional<detail::DatabaseBuilder> current;
  const bool read = evidence([&](const grammar::DbPiece& piece) {
    if (piece.first) current.emplace(ctx, piece.db.loc, piece.expected_atoms);
    current->add(piece.db);
    if (!piece.last) return;
    auto built = current->finish();
    current.reset();
    if (built) out.databases.push_back(std::move(*built));
  });
  if (!read) return std::nullopt;

  // The built-in successor functions over the final domains (only when all went well: a
  // failed database was dropped above).
  // RockIt's numeric extension first: its values are constants the successors may use.
  if (diags.error_count() == errors_before) detail::add_numeric_atoms(ctx, out.databases);
  if (diags.error_count() == errors_before) detail::add_successor_atoms(ctx, out.databases);

  for (std::size_t p = 0; p < ctx.model.predicates.size(); ++p) {
    if (ctx.pred_used[p]) continue;
    const PredicateInfo& info = ctx.model.predicates[p];
    diags.warning("unused-predicate", info.decl,
                  fmt::format("predicate '{}' is declared but never used", info.name));
  }

  // Weights with `domSize(t)` (ProbCog), now that the domains are final.
  for (detail::PendingFormula& f : pending) {
    if (!f.deferred_weight) continue;
    auto w = detail::evaluate_weight(*f.deferred_weight, diags, &ctx.model);
    if (w) detail::set_formula_weight(f, *w, f.deferred_weight->loc, diags);
  }

  if (diags.error_count() > errors_before) return std::nullopt;
  ctx.model.formulas.reserve(pending.size());
  for (detail::PendingFormula& f : pending) {
    detail::expand_formula(ctx, std::move(f), ctx.model.formulas);
  }
  for (const auto& [decl, index] : constraints) {
    std::vector<std::uint32_t> copies;
    for (std::uint32_t i = 0; i < ctx.model.formulas.size(); ++i) {
      if (ctx.model.formulas[i].source_index == index) copies.push_back(i);
    }
    if (copies.size() != 1) {
      diags.error(decl->loc, fmt::format("a probability constraint on a formula with {} copies "
                                         "('+' or '*' expansion) is not supported yet",
                                         copies.size()));
      continue;
    }
    const Formula& f = ctx.model.formulas[copies[0]].formula;
    const bool literal =
        f.op == Formula::Op::Atom || (f.op == Formula::Op::Not && f.children.size() == 1 &&
                                      f.children[0].op == Formula::Op::Atom);
    if (!literal) {
      diags.error(decl->loc,
                  "a probability constraint on a formula other than an atom or a "
                  "negated atom is not supported yet");
      continue;
    }
    ctx.model.probability_constraints.push_back({copies[0], decl->probability, decl->loc});
  }
  if (diags.error_count() > errors_before) return std::nullopt;
  out.model = std::move(ctx.model);
  return out;
}

bool QueryPattern::matches(std::span<const ConstId> atom_args) const {
  for (std::size_t a = 0; a < args.size() && a < atom_args.size(); ++a) {
    if (args[a] && *args[a] != atom_args[a]) return false;
  }
  for (std::size_t a = 0; a < same_as.size() && a < atom_args.size(); ++a) {
    if (same_as[a] >= 0 && atom_args[a] != atom_args[static_cast<std::size_t>(same_as[a])]) {
      return false;
    }
  }
  return true;
}

std::optional<std::vector<QueryPattern>> resolve_query(const Model& model,
                                                       const std::vector<ast::QueryItem>& items,
                                                       grammar::Diagnostics& diags) {
  const std::size_t errors_before = diags.error_count();
  std::vector<QueryPattern> out;
  for (const ast::QueryItem& item : items) {
    auto p = model.find_predicate(item.predicate);
    if (!p) {
      std::string msg = fmt::format("unknown predicate '{}' in query", item.predicate);
      if (auto close = detail::closest_predicate(model, item.predicate)) {
        msg += fmt::format("; did you mean '{}'?", model.predicate(*close).name);
      }
      diags.error(item.loc, msg);
      continue;
    }
    QueryPattern q;
    q.pred = *p;
    const PredicateInfo& info = model.predicate(*p);
    if (item.has_args) {
      if (item.args.size() != info.arity()) {
        Diagnostic& d = diags.error(
            item.loc,
            fmt::format("predicate '{}' takes {} argument{} but the query gives {}", info.name,
                        info.arity(), info.arity() == 1 ? "" : "s", item.args.size()));
        d.notes.push_back({info.decl, fmt::format("'{}' is declared here", info.name)});
        continue;
      }
      bool ok = true;
      bool repeats = false;
      std::vector<int> same_as(item.args.size(), -1);
      for (std::size_t i = 0; i < item.args.size(); ++i) {
        const ast::Term& t = item.args[i];
        if (t.kind == ast::Term::Kind::Variable) {
          q.args.emplace_back(std::nullopt);
          for (std::size_t j = 0; j < i; ++j) {
            const ast::Term& u = item.args[j];
            if (u.kind != ast::Term::Kind::Variable || u.name != t.name) continue;
            if (info.arg_types[j] != info.arg_types[i]) {
              diags.error(t.loc, fmt::format("query variable '{}' stands for a '{}' and a '{}'",
                                             t.name, model.type(info.arg_types[j]).name,
                                             model.type(info.arg_types[i]).name));
              ok = false;
            }
            same_as[i] = static_cast<int>(j);
            repeats = true;
            break;
          }
          continue;
        }
        if (t.kind == ast::Term::Kind::Function) {
          diags.error(t.loc, "function terms in queries: functions are not supported yet");
          ok = false;
          continue;
        }
        auto c = model.constants.find(t.name);
        const TypeInfo& type = model.type(info.arg_types[i]);
        bool member = false;
        if (c) {
          for (ConstId d : type.domain) member = member || d == *c;
        }
        if (!member) {
          diags.error(
              t.loc, fmt::format("unknown constant '{}' of type '{}' in query", t.name, type.name));
          ok = false;
          continue;
        }
        q.args.emplace_back(*c);
      }
      if (!ok) continue;
      if (repeats) q.same_as = std::move(same_as);
      // All positions free (and none tied) is the same as the bare predicate name.
      bool all_free = !repeats;
      for (const auto& a : q.args) all_free = all_free && !a.has_value();
      if (all_free) q.args.clear();
    }
    out.push_back(std::move(q));
  }
  if (diags.error_count() > errors_before) return std::nullopt;
  return out;
}

}  // namespace ksmc::engine
