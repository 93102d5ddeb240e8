#include "engine/ground/binding_join.hpp"

#include <algorithm>
#include <limits>

namespace ksmc::engine::detail {

const JoinIndex::Pred& JoinIndex::get(PredId p) {
  Pred& pi = preds_[index(p)];
  if (pi.built) return pi;
  pi.built = true;
  const ModelAtoms& atoms = table_->atoms();
  const PredicateInfo& info = atoms.model().predicate(p);
  pi.arity = static_cast<std::uint32_t>(info.arity());
  std::vector<std::uint64_t> keys = table_->explicit_keys(p);
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<ConstId> args;
  for (std::uint64_t k : keys) {
    if (table_->value(p, table_->get(p, k)) == Value::False) continue;
    atoms.args_of(p, k, args);
    pi.tuples.insert(pi.tuples.end(), args.begin(), args.end());
    ++pi.count;
  }
  pi.begin.resize(pi.arity);
  pi.items.resize(pi.arity);
  pi.max_bucket.assign(pi.arity, 0);
  for (std::uint32_t a = 0; a < pi.arity; ++a) {
    const TypeId t = info.arg_types[a];
    auto& begin = pi.begin[a];
    begin.assign(atoms.model().type(t).domain.size() + 1, 0);
    for (std::size_t i = 0; i < pi.count; ++i) {
      ++begin[atoms.position(t, pi.tuples[i * pi.arity + a]) + 1];
    }
    for (std::size_t i = 1; i < begin.size(); ++i) {
      pi.max_bucket[a] = std::max(pi.max_bucket[a], begin[i]);
      begin[i] += begin[i - 1];
    }
    auto& items = pi.items[a];
    items.assign(pi.count, 0);
    std::vector<std::uint32_t> fill(begin.begin(), begin.end() - 1);
    for (std::size_t i = 0; i < pi.count; ++i) {
      items[fill[atoms.position(t, pi.tuples[i * pi.arity + a])]++] = static_cast<std::uint32_t>(i);
    }
  }
  return pi;
}

bool literal_true(const AtomTable& table, const FoLiteral& lit, const Binding& b) {
  switch (lit.kind) {
    case FoLiteral::Kind::Equal: {
      const auto side = [&](const Term& t) {
        return t.kind == Term::Kind::Constant ? t.id : b[t.id];
      };
      return (side(lit.terms[0]) == side(lit.terms[1])) != lit.negated;
    }
    case FoLiteral::Kind::Atom: {
      const std::uint64_t k = table.atoms().key(lit.pred, lit.terms, b);
      const Value v = table.value(lit.pred, table.get(lit.pred, k));
      if (v == Value::Unknown) return false;
      return (v == Value::True) != lit.negated;
    }
    case FoLiteral::Kind::Quantified:
      return false;
  }
  return false;
}

bool clause_open(const AtomTable& table, const FoClause& clause, const Binding& b) {
  for (const FoLiteral& lit : clause.lits) {
    if (literal_true(table, lit, b)) return false;
  }
  return true;
}

namespace {

bool all_bound(const FoLiteral& lit, const std::vector<std::uint8_t>& bound) {
  for (std::uint32_t v : lit.vars) {
    if (bound[v] == 0) return false;
  }
  return true;
}

void add_domain_step(ClausePlan& plan, std::uint32_t v, const std::vector<Variable>& vars,
                     const Model& model, std::vector<std::uint8_t>& bound) {
  JoinStep s;
  s.var = v;
  s.type = vars.at(v).type;
  plan.estimate *= static_cast<double>(model.type(s.type).domain.size());
  plan.steps.push_back(std::move(s));
  bound[v] = 1;
}

}  // namespace

ClausePlan plan_clause(const FoClause* clause, const std::vector<std::uint32_t>& free_vars,
                       const std::vector<Variable>& vars, const AtomTable& table, JoinIndex& jx) {
  const Model& model = table.atoms().model();
  ClausePlan plan;
  std::vector<std::uint8_t> bound(vars.size(), 0);
  if (clause == nullptr) {
    for (std::uint32_t v : free_vars) add_domain_step(plan, v, vars, model, bound);
    return plan;
  }
  const std::size_t nlits = clause->lits.size();
  std::vector<std::uint8_t> is_join(nlits, 0);
  std::vector<std::uint32_t> candidates;
  for (std::size_t i = 0; i < nlits; ++i) {
    const FoLiteral& lit = clause->lits[i];
    if (lit.kind == FoLiteral::Kind::Atom && lit.negated && table.closed_world(lit.pred)) {
      candidates.push_back(static_cast<std::uint32_t>(i));
    }
  }
  // Joins, cheapest first: a literal with a bound or constant argument goes through the index.
  while (!candidates.empty()) {
    double best_cost = std::numeric_limits<double>::infinity();
    std::size_t best = 0;
    int best_arg = -1;
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      const FoLiteral& lit = clause->lits[candidates[c]];
      if (all_bound(lit, bound)) {  // no new variable: checked like any other literal
        best = c;
        best_cost = -1;
        break;
      }
      const JoinIndex::Pred& pi = jx.get(lit.pred);
      double cost = static_cast<double>(pi.count);
      int arg = -1;
      for (std::size_t a = 0; a < lit.terms.size(); ++a) {
        const Term& t = lit.terms[a];
        double bucket = 0;
        if (t.kind == Term::Kind::Constant) {
          const TypeId ty = model.predicate(lit.pred).arg_types[a];
          const std::uint32_t pos = table.atoms().position(ty, make_id<ConstId>(t.id));
          bucket = pos == kNoPosition ? 0 : pi.begin[a][pos + 1] - pi.begin[a][pos];
        } else if (bound[t.id] != 0) {
          bucket = pi.max_bucket[a];
        } else {
          continue;
        }
        if (bucket <= cost) {
          cost = bucket;
          arg = static_cast<int>(a);
        }
      }
      if (cost < best_cost) {
        best_cost = cost;
        best = c;
        best_arg = arg;
      }
    }
    const std::uint32_t li = candidates[best];
    candidates.erase(candidates.begin() + static_cast<std::ptrdiff_t>(best));
    if (best_cost < 0) continue;
    const FoLiteral& lit = clause->lits[li];
    JoinStep s;
    s.join = true;
    s.lit = li;
    s.pred = lit.pred;
    s.index_arg = best_arg;
    for (const Term& t : lit.terms) {
      if (t.kind == Term::Kind::Constant) {
        s.actions.push_back({TermAction::K::Const, t.id});
      } else if (bound[t.id] != 0) {
        s.actions.push_back({TermAction::K::Check, t.id});
      } else {
        s.actions.push_back({TermAction::K::Bind, t.id});
        bound[t.id] = 1;
      }
    }
    is_join[li] = 1;
    plan.estimate *= best_cost;
    plan.steps.push_back(std::move(s));
  }
  // The clause's other variables: the one completing the most literals first.
  for (;;) {
    std::uint32_t best_var = kUnbound;
    int best_score = -1;
    for (std::uint32_t v : clause->vars) {
      if (bound[v] != 0) continue;
      bound[v] = 1;
      int score = 0;
      for (const FoLiteral& lit : clause->lits) {
        if (lit.kind != FoLiteral::Kind::Quantified && all_bound(lit, bound)) ++score;
      }
      bound[v] = 0;
      if (score > best_score) {
        best_score = score;
        best_var = v;
      }
    }
    if (best_var == kUnbound) break;
    add_domain_step(plan, best_var, vars, model, bound);
  }
  for (std::uint32_t v : free_vars) {
    if (bound[v] == 0) add_domain_step(plan, v, vars, model, bound);
  }
  // Each non-join literal is checked right after the step that binds its last variable.
  for (std::size_t i = 0; i < nlits; ++i) {
    const FoLiteral& lit = clause->lits[i];
    if (is_join[i] != 0 || lit.kind == FoLiteral::Kind::Quantified) continue;
    if (lit.vars.empty()) {
      plan.initial_checks.push_back(static_cast<std::uint32_t>(i));
      continue;
    }
    std::vector<std::uint8_t> seen(vars.size(), 0);
    for (std::size_t s = 0; s < plan.steps.size(); ++s) {
      const JoinStep& st = plan.steps[s];
      if (st.join) {
        for (const TermAction& a : st.actions) {
          if (a.k == TermAction::K::Bind) seen[a.value] = 1;
        }
      } else {
        seen[st.var] = 1;
      }
      if (all_bound(lit, seen)) {
        plan.steps[s].checks.push_back(static_cast<std::uint32_t>(i));
        break;
      }
    }
  }
  return plan;
}

}  // namespace ksmc::engine::detail
