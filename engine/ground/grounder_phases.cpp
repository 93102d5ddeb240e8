// The phases of one ground() call: evidence, query atoms, formulas, soft evidence, and the
// accounting of atoms left out of the network.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "engine/ground/binding_join.hpp"
#include "engine/ground/ground_run.hpp"
#include "engine/ground/prepared_formula.hpp"

namespace ksmc::engine::detail {

bool load_evidence(GroundRun& run, std::vector<std::pair<PredId, std::uint64_t>>& soft,
                   std::vector<double>& soft_p) {
  bool ok = true;
  const ModelAtoms& atoms = run.table.atoms();
  for (std::size_t i = 0; i < run.db.atoms.size(); ++i) {
    const EvidenceAtom& ea = run.db.atoms[i];
    const PredId p = ea.pred;
    std::uint64_t key = 0;
    try {
      key = atoms.key(p, ea.args);
    } catch (const std::logic_error& e) {
      run.diags.error(ea.loc, std::string(e.what()).substr(10));  // drop "grounder: "
      ok = false;
      continue;
    }
    std::uint32_t state = kStateUnknown;
    // A soft probability as a plain flag and value (GCC 12 warns that a copied optional<double>
    // "may be used uninitialized" once this is inlined).
    bool soft_atom = ea.soft_probability.has_value();
    const double prob = ea.soft_probability.value_or(0.0);
    if (ea.truth == EvidenceAtom::Truth::True) state = kStateTrue;
    if (ea.truth == EvidenceAtom::Truth::False) state = kStateFalse;
    if (soft_atom) {
      // Probabilities 0 and 1 are hard evidence: log(p / (1 - p)) would be infinite.
      if (prob >= 1.0) state = kStateTrue;
      if (prob <= 0.0) state = kStateFalse;
      if (state != kStateUnknown) soft_atom = false;
    }
    // Stored already: the table holds a state other than the default for it.
    if (run.table.get(p, key) != kStateDefault) {
      const EvidenceAtom& prev = run.db.atoms[run.evidence_at.find(p, key)];
      if (prev.truth == ea.truth && prev.soft_probability == ea.soft_probability) continue;
      auto& d = run.diags.error(ea.loc, "conflicting evidence for " + run.atom_text(p, key));
      d.notes.push_back({prev.loc, "first given here"});
      ok = false;
      continue;
    }
    run.evidence_at.insert(p, key, static_cast<std::uint32_t>(i), ea.loc);
    run.table.set(p, key, state);
    run.table.add_explicit(p, key);
    if (state != kStateUnknown) ++run.fixed_count[index(p)];
    if (soft_atom) {
      soft.emplace_back(p, key);
      soft_p.push_back(prob);
    }
  }
  return ok;
}

bool create_query_atoms(GroundRun& run, const QueryMatcher& query) {
  const ModelAtoms& atoms = run.table.atoms();
  for (const QueryPattern& q : query.patterns()) {
    const PredicateInfo& info = run.model.predicate(q.pred);
    std::uint64_t n = 1;
    std::vector<std::uint64_t> fixed_pos(info.arity(), 0);
    std::vector<std::uint8_t> is_fixed(info.arity(), 0);
    for (std::size_t a = 0; a < info.arity(); ++a) {
      if (a < q.args.size() && q.args[a]) {
        const std::uint32_t pos = atoms.position(info.arg_types[a], *q.args[a]);
        if (pos == kNoPosition) {
          n = 0;
          break;
        }
        fixed_pos[a] = pos;
        is_fixed[a] = 1;
      } else if (a < q.same_as.size() && q.same_as[a] >= 0) {
        is_fixed[a] = 1;  // follows the earlier position of the same variable
      } else {
        n *= run.model.type(info.arg_types[a]).domain.size();
      }
    }
    if (n > run.options.max_atoms) {
      run.diags.error(
          SourceLoc{},
          "the query " + info.name + " would have " + std::to_string(n) +
              " atoms (more than the bound " + std::to_string(run.options.max_atoms) +
              "); query fewer atoms, or only those in ground formulas (--no-unconstrained-query)");
      return false;
    }
    // Mixed-radix counter over the free arguments, last argument fastest.
    std::vector<std::uint64_t> pos(fixed_pos);
    for (std::uint64_t i = 0; i < n; ++i) {
      if (run.poll.tick()) stop_if_asked(run, "query atoms");
      std::uint64_t key = 0;
      for (std::size_t a = 0; a < info.arity(); ++a) {
        if (a < q.same_as.size() && q.same_as[a] >= 0) {
          pos[a] = pos[static_cast<std::size_t>(q.same_as[a])];
        }
        key += pos[a] * atoms.stride(q.pred, a);
      }
      if (run.table.value(q.pred, run.table.get(q.pred, key)) == Value::Unknown) {
        run.builder.create(q.pred, key);
      }
      for (std::size_t a = info.arity(); a-- > 0;) {
        if (is_fixed[a] != 0) continue;
        if (++pos[a] < run.model.type(info.arg_types[a]).domain.size()) break;
        pos[a] = 0;
      }
    }
  }
  return true;
}

namespace {

std::string binding_text(const Model& model, const WeightedFormula& wf,
                         const std::vector<std::uint32_t>& free_vars, const Binding& b) {
  std::string s;
  for (std::uint32_t v : free_vars) {
    if (!s.empty()) s += ", ";
    s += wf.variables[v].name + "=";
    s += b[v] == kUnbound ? std::string("?") : model.constants.name(make_id<ConstId>(b[v]));
  }
  return s.empty() ? std::string("(no variables)") : s;
}

/// Notes naming the evidence that decides the atoms of a violated grounding.
std::vector<grammar::DiagnosticNote> evidence_notes(GroundRun& run, const PreparedFormula& pf,
                                                    const Binding& b) {
  std::vector<grammar::DiagnosticNote> notes;
  for (const FoClause& c : pf.pos) {
    for (const FoLiteral& lit : c.lits) {
      if (lit.kind != FoLiteral::Kind::Atom || notes.size() >= 8) continue;
      const std::uint64_t k = run.table.atoms().key(lit.pred, lit.terms, b);
      const Value v = run.table.value(lit.pred, run.table.get(lit.pred, k));
      if (v == Value::Unknown) continue;
      const std::string text = run.atom_text(lit.pred, k);
      const SourceLoc loc = run.evidence_loc(lit.pred, k);
      std::string msg = text + (v == Value::True ? " is true" : " is false");
      if (!loc.valid()) msg += " (closed world: not in the evidence, or forced by a mutex block)";
      grammar::DiagnosticNote note{loc, msg};
      if (std::find(notes.begin(), notes.end(), note) == notes.end()) notes.push_back(note);
    }
  }
  return notes;
}

double product_of_domains(const Model& model, const WeightedFormula& wf,
                          const std::vector<std::uint32_t>& free_vars) {
  double total = 1;
  for (std::uint32_t v : free_vars) {
    total *= static_cast<double>(model.type(wf.variables[v].type).domain.size());
  }
  return total;
}

}  // namespace

bool ground_formulas(GroundRun& run, const std::vector<PreparedFormula>& formulas) {
  GroundStats& st = run.net.mutable_stats();
  const std::size_t nf = run.model.formulas.size();
  st.features_per_formula.assign(nf, 0);
  st.clauses_per_formula.assign(nf, 0);
  st.groundings_per_formula.assign(nf, 0);
  st.true_by_evidence_per_formula.assign(nf, 0);
  st.false_by_evidence_per_formula.assign(nf, 0);
  st.considered_per_formula.assign(nf, 0);
  JoinIndex jx(run.table);
  bool ok = true;
  for (const PreparedFormula& pf : formulas) {
    const WeightedFormula& wf = run.model.formulas[pf.index];
    const auto stop_here = [&](double estimate) {
      GroundingStopped::Progress p;
      p.reason = run.poll.reason();
      p.phase = "formulas";
      p.formula = pf.index;
      p.formulas = nf;
      p.loc = wf.loc;
      p.enumerated = run.poll.count();
      p.estimate = estimate;
      run.builder.discard();
      throw GroundingStopped(std::move(p));
    };
    run.poll.reset_count();
    if (run.poll.check()) stop_here(0);
    const double total = product_of_domains(run.model, wf, pf.free_vars);
    st.groundings_per_formula[pf.index] = total;
    std::vector<ClausePlan> plans;
    double estimate = 0;
    if (pf.enumerate_all) {
      plans.push_back(plan_clause(nullptr, pf.free_vars, wf.variables, run.table, jx));
    } else {
      for (const FoClause& c : pf.pos) {
        plans.push_back(plan_clause(&c, pf.free_vars, wf.variables, run.table, jx));
      }
    }
    for (const ClausePlan& p : plans) estimate += p.estimate;
    if (estimate > static_cast<double>(run.options.max_ground)) {
      run.diags.error(wf.loc, "formula would produce up to " +
                                  std::to_string(static_cast<unsigned long long>(estimate)) +
                                  " candidate groundings (more than the bound " +
                                  std::to_string(run.options.max_ground) + ", --max-ground)");
      ok = false;
      continue;
    }
    Binding b(wf.variables.size(), kUnbound);
    run.builder.set_variables(&wf.variables);
    const std::vector<FoClause>& emit = pf.negated ? pf.neg : pf.pos;
    const double weight = wf.hard ? 0.0 : std::abs(wf.weight);
    std::uint64_t considered = 0, trues = 0, falses = 0, residual = 0, clauses = 0;
    std::string first_violation;
    std::vector<grammar::DiagnosticNote> violation_notes;
    bool stop = false;
    const auto on_binding = [&](std::size_t ci, Binding& bind) {
      for (std::size_t j = 0; j < ci; ++j) {  // generated already by an earlier clause
        if (clause_open(run.table, pf.pos[j], bind)) return true;
      }
      ++considered;
      const NetworkBuilder::Status s = pf.tree_fallback
                                           ? run.builder.ground_tree(wf.formula, pf.negated, bind)
                                           : run.builder.ground_clauses(emit, bind);
      using S = NetworkBuilder::Status;
      const bool f_true = pf.negated ? s == S::False : s == S::True;
      const bool f_false = pf.negated ? s == S::True : s == S::False;
      if (f_true || f_false) {
        run.builder.discard();
        if (f_true) {
          ++trues;
          return true;
        }
        ++falses;
        if (!wf.hard) return true;
        if (first_violation.empty()) {
          first_violation = binding_text(run.model, wf, pf.free_vars, bind);
          violation_notes = evidence_notes(run, pf, bind);
        }
        if (!run.options.hard_violation_is_error) {
          run.net.set_hard_violation("evidence violates hard formula " + wf.text + " for " +
                                     first_violation);
          stop = true;
          return false;
        }
        return true;
      }
      clauses += run.builder.buffered_clauses();
      ++residual;
      run.builder.commit(weight, wf.hard, pf.negated, pf.index);
      return true;
    };
    try {
      for (std::size_t ci = 0; ci < plans.size() && !stop; ++ci) {
        const FoClause* clause = pf.enumerate_all ? nullptr : &pf.pos[ci];
        run_plan(
            plans[ci], clause, run.table, jx, b,
            [&](Binding& bind) { return on_binding(ci, bind); }, &run.poll);
        if (run.poll.stopped()) stop_here(estimate);
      }
    } catch (const ClauseBoundError& e) {
      run.builder.discard();
      run.diags.error(wf.loc, std::string("grounding ") +
                                  binding_text(run.model, wf, pf.free_vars, b) +
                                  " of this formula has " + e.what() +
                                  " (existential quantifiers expanded over their domains)");
      ok = false;
      continue;
    }
    if (stop) return true;
    if (wf.hard && falses > 0) {
      auto& d = run.diags.error(
          wf.loc, "evidence violates hard formula " + wf.text + " for " + first_violation);
      for (auto& n : violation_notes) d.notes.push_back(std::move(n));
      if (falses > 1) {
        d.notes.push_back({SourceLoc{}, "the evidence violates " + std::to_string(falses) +
                                            " groundings of this formula"});
      }
      ok = false;
    }
    st.features_per_formula[pf.index] = residual;
    st.clauses_per_formula[pf.index] = clauses;
    st.considered_per_formula[pf.index] = considered;
    st.false_by_evidence_per_formula[pf.index] = falses;
    const double satisfied = total - static_cast<double>(considered) + static_cast<double>(trues);
    st.true_by_evidence_per_formula[pf.index] = satisfied;
    st.groundings_considered += considered;
    st.groundings_satisfied += trues;
    st.groundings_false += falses;
    if (!wf.hard) {
      // Satisfied groundings contribute exp(w); a sign-normalized residual exp(w) * exp(-w !F).
      double c = wf.weight * satisfied;
      if (pf.negated) c += wf.weight * static_cast<double>(residual);
      if (c != 0) run.net.add_log_constant(c);
    }
  }
  return ok;
}

void add_soft_evidence(GroundRun& run, const std::vector<std::pair<PredId, std::uint64_t>>& soft,
                       const std::vector<double>& soft_p) {
  for (std::size_t i = 0; i < soft.size(); ++i) {
    const auto [p, key] = soft[i];
    const double w = std::log(soft_p[i] / (1.0 - soft_p[i]));
    const Value v = run.table.value(p, run.table.get(p, key));
    if (v != Value::Unknown) {  // fixed by a mutex block: the unit feature is decided
      if (v == Value::True) run.net.add_log_constant(w);
      continue;
    }
    const AtomId a = run.builder.create(p, key);
    const Literal lit = Literal::make(a, w < 0);
    const std::uint32_t end = 1;
    run.net.add_feature_flat(std::abs(w), false, w < 0, GroundFeature::kSoftEvidence, {&lit, 1},
                             {&end, 1});
    if (w < 0) run.net.add_log_constant(w);
    ++run.net.mutable_stats().soft_evidence_features;
  }
}

void account_outside_atoms(GroundRun& run) {
  // Unknown atoms: every non-fixed atom of an open-world predicate, and the explicitly unknown
  // atoms of closed-world ones. Those not in the network each double the sum over worlds.
  double unknown = 0;
  for (std::size_t pi = 0; pi < run.model.predicates.size(); ++pi) {
    const PredId p = make_id<PredId>(pi);
    if (!run.table.closed_world(p)) {
      unknown += static_cast<double>(run.table.atoms().num_atoms(p)) -
                 static_cast<double>(run.fixed_count[pi]);
    } else {
      for (const std::uint64_t key : run.table.explicit_keys(p)) {
        if (run.table.value(p, run.table.get(p, key)) == Value::Unknown) unknown += 1;
      }
    }
  }
  const double outside = unknown - static_cast<double>(run.net.num_atoms());
  run.net.mutable_stats().unconstrained_atoms_outside = outside;
  if (outside > 0) run.net.add_log_constant(outside * std::log(2.0));
}

}  // namespace ksmc::engine::detail
