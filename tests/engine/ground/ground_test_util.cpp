#include "ground_test_util.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "grammar/parse.hpp"

namespace ksmc::engine::testing {

namespace {

std::unique_ptr<TextModel> build(std::unique_ptr<TextModel> m,
                                 std::optional<grammar::ast::MlnFile> mln,
                                 std::optional<grammar::ast::DbFile> db) {
  if (mln && db && !m->diags.has_errors()) {
    auto built = build_model(*mln, {*db}, m->diags);
    if (built) {
      m->built = std::move(*built);
      if (m->built.databases.empty()) m->built.databases.emplace_back();
      m->ok = !m->diags.has_errors();
    }
  }
  m->errors = m->diags.render(m->sources);
  return m;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

double log_sum_exp(const std::vector<double>& xs) {
  double m = -std::numeric_limits<double>::infinity();
  for (double x : xs) m = std::max(m, x);
  if (!std::isfinite(m)) return m;
  double s = 0;
  for (double x : xs) s += std::exp(x - m);
  return m + std::log(s);
}

}  // namespace

std::unique_ptr<TextModel> load_text(const std::string& mln, const std::string& db) {
  auto m = std::make_unique<TextModel>();
  auto ast = grammar::parse_mln_text("test.mln", mln, m->sources, m->diags);
  auto dba = grammar::parse_db_text("test.db", db, m->sources, m->diags);
  return build(std::move(m), std::move(ast), std::move(dba));
}

std::unique_ptr<TextModel> load_files(const std::string& mln_path, const std::string& db_path) {
  auto m = std::make_unique<TextModel>();
  auto ast = grammar::parse_mln_file(mln_path, m->sources, m->diags);
  auto dba = grammar::parse_db_file(db_path, m->sources, m->diags);
  return build(std::move(m), std::move(ast), std::move(dba));
}

std::vector<QueryPattern> query(TextModel& m, const std::string& text) {
  auto items = grammar::parse_query_text("query", text, m.sources, m.diags);
  if (!items) return {};
  auto q = resolve_query(m.built.model, *items, m.diags);
  return q ? *q : std::vector<QueryPattern>{};
}

Grounded ground_text(TextModel& m, const std::vector<QueryPattern>& q,
                     const GroundOptions& options) {
  grammar::Diagnostics diags;
  Grounded g;
  g.net = ground(m.built.model, m.db(), q, options, diags);
  g.errors = diags.render(m.sources);
  return g;
}

double brute_force_log_sum(const Model& model, const Database& db,
                           const std::vector<QueryPattern>& q, const GroundOptions& options) {
  // Every ground atom gets a global index: offset of its predicate + mixed-radix key.
  const std::size_t np = model.predicates.size();
  std::vector<std::size_t> offset(np + 1, 0);
  for (std::size_t p = 0; p < np; ++p) {
    std::size_t n = 1;
    for (TypeId t : model.predicates[p].arg_types) n *= model.type(t).domain.size();
    offset[p + 1] = offset[p] + n;
  }
  const auto pos = [&](TypeId t, std::uint32_t c) {
    const auto& d = model.type(t).domain;
    return static_cast<std::size_t>(std::find(d.begin(), d.end(), make_id<ConstId>(c)) - d.begin());
  };
  const auto atom_index = [&](PredId p, const std::vector<std::uint32_t>& args) {
    std::size_t k = 0;
    const auto& types = model.predicate(p).arg_types;
    for (std::size_t i = 0; i < args.size(); ++i) {
      k = k * model.type(types[i]).domain.size() + pos(types[i], args[i]);
    }
    return offset[index(p)] + k;
  };
  // World assumptions, as documented for ground().
  std::vector<int> closed(np, 0), queried(np, 0), ow(np, 0), cw(np, 0);
  for (const auto& qp : q) queried[index(qp.pred)] = 1;
  for (PredId p : options.open_world) ow[index(p)] = 1;
  for (PredId p : options.closed_world) cw[index(p)] = 1;
  for (PredId p : db.declared_closed) closed[index(p)] = 1;
  for (const auto& a : db.atoms) closed[index(a.pred)] = 1;
  for (std::size_t p = 0; p < np; ++p) {
    if (cw[p] || model.predicates[p].closed_world_decl) closed[p] = 1;
    if (queried[p] || ow[p]) closed[p] = 0;
  }
  // -1 unknown, 0 false, 1 true.
  std::vector<int> fixed(offset[np], 0);
  for (std::size_t p = 0; p < np; ++p) {
    if (!closed[p]) std::fill(fixed.begin() + offset[p], fixed.begin() + offset[p + 1], -1);
  }
  std::vector<std::pair<std::size_t, double>> soft;
  for (const auto& a : db.atoms) {
    std::vector<std::uint32_t> args;
    for (ConstId c : a.args) args.push_back(index(c));
    const std::size_t i = atom_index(a.pred, args);
    fixed[i] = a.truth == EvidenceAtom::Truth::True    ? 1
               : a.truth == EvidenceAtom::Truth::False ? 0
                                                       : -1;
    if (a.soft_probability) soft.emplace_back(i, *a.soft_probability);
  }
  std::vector<std::size_t> unknown;
  for (std::size_t i = 0; i < fixed.size(); ++i) {
    if (fixed[i] < 0) unknown.push_back(i);
  }
  if (unknown.size() > 22) throw std::runtime_error("brute force: too many unknown atoms");
  std::vector<int> world(fixed);

  std::function<bool(const Formula&, std::vector<std::uint32_t>&, const WeightedFormula&)> eval;
  eval = [&](const Formula& f, std::vector<std::uint32_t>& b, const WeightedFormula& wf) -> bool {
    const auto val = [&](const Term& t) { return t.kind == Term::Kind::Constant ? t.id : b[t.id]; };
    switch (f.op) {
      case Formula::Op::True:
        return true;
      case Formula::Op::False:
        return false;
      case Formula::Op::Atom: {
        std::vector<std::uint32_t> args;
        for (const Term& t : f.terms) args.push_back(val(t));
        return world[atom_index(f.pred, args)] == 1;
      }
      case Formula::Op::Equal:
        return val(f.terms[0]) == val(f.terms[1]);
      case Formula::Op::Not:
        return !eval(f.children[0], b, wf);
      case Formula::Op::And:
        for (const auto& c : f.children)
          if (!eval(c, b, wf)) return false;
        return true;
      case Formula::Op::Or:
        for (const auto& c : f.children)
          if (eval(c, b, wf)) return true;
        return false;
      case Formula::Op::Implies:
        return !eval(f.children[0], b, wf) || eval(f.children[1], b, wf);
      case Formula::Op::Iff:
        return eval(f.children[0], b, wf) == eval(f.children[1], b, wf);
      case Formula::Op::Exists:
      case Formula::Op::Forall: {
        const bool exists = f.op == Formula::Op::Exists;
        std::function<bool(std::size_t)> rec = [&](std::size_t i) -> bool {
          if (i == f.bound.size()) return eval(f.children[0], b, wf);
          const std::uint32_t v = f.bound[i];
          const std::uint32_t saved = b[v];
          bool result = !exists;
          for (ConstId c : model.type(wf.variables[v].type).domain) {
            b[v] = index(c);
            if (rec(i + 1) == exists) {
              result = exists;
              break;
            }
          }
          b[v] = saved;
          return result;
        };
        return rec(0);
      }
    }
    return false;
  };
  // Free variables of each formula (not bound by a quantifier anywhere).
  std::vector<std::vector<std::uint32_t>> free_vars(model.formulas.size());
  for (std::size_t i = 0; i < model.formulas.size(); ++i) {
    const auto& wf = model.formulas[i];
    std::vector<int> bound(wf.variables.size(), 0);
    std::function<void(const Formula&)> mark = [&](const Formula& f) {
      for (auto v : f.bound) bound[v] = 1;
      for (const auto& c : f.children) mark(c);
    };
    mark(wf.formula);
    for (std::uint32_t v = 0; v < wf.variables.size(); ++v)
      if (!bound[v]) free_vars[i].push_back(v);
  }
  std::vector<double> terms;
  for (std::uint64_t s = 0; s < (std::uint64_t{1} << unknown.size()); ++s) {
    for (std::size_t i = 0; i < unknown.size(); ++i) world[unknown[i]] = (s >> i) & 1;
    bool possible = true;
    // Mutex blocks over all atoms.
    for (std::size_t p = 0; p < np && possible; ++p) {
      const auto& info = model.predicates[p];
      for (std::size_t a = 0; a < info.arity(); ++a) {
        if (info.arg_constraints[a] == ArgConstraint::None) continue;
        std::size_t stride = 1;
        for (std::size_t j = a + 1; j < info.arity(); ++j)
          stride *= model.type(info.arg_types[j]).domain.size();
        const std::size_t dom = model.type(info.arg_types[a]).domain.size();
        const std::size_t n = offset[p + 1] - offset[p];
        for (std::size_t k = 0; k < n; ++k) {
          if ((k / stride) % dom != 0) continue;
          int trues = 0;
          for (std::size_t d = 0; d < dom; ++d) trues += world[offset[p] + k + d * stride];
          if (trues > 1 || (trues == 0 && info.arg_constraints[a] == ArgConstraint::ExactlyOne))
            possible = false;
        }
      }
    }
    if (!possible) continue;
    double sum = 0;
    for (std::size_t i = 0; i < model.formulas.size() && possible; ++i) {
      const auto& wf = model.formulas[i];
      std::vector<std::uint32_t> b(wf.variables.size(), 0);
      std::function<void(std::size_t)> rec = [&](std::size_t k) {
        if (!possible) return;
        if (k == free_vars[i].size()) {
          const bool t = eval(wf.formula, b, wf);
          if (wf.hard && !t) possible = false;
          if (!wf.hard && t) sum += wf.weight;
          return;
        }
        for (ConstId c : model.type(wf.variables[free_vars[i][k]].type).domain) {
          b[free_vars[i][k]] = index(c);
          rec(k + 1);
        }
      };
      rec(0);
    }
    if (!possible) continue;
    for (auto [i, p] : soft) {
      if (world[i] == 1) sum += std::log(p / (1 - p));
    }
    terms.push_back(sum);
  }
  return log_sum_exp(terms);
}

double network_log_sum(const GroundNetwork& net) {
  const std::size_t n = net.num_atoms();
  if (n > 24) throw std::runtime_error("network brute force: too many atoms");
  std::vector<double> terms;
  std::vector<std::uint8_t> v(n);
  for (std::uint64_t s = 0; s < (std::uint64_t{1} << n); ++s) {
    for (std::size_t i = 0; i < n; ++i) v[i] = (s >> i) & 1;
    bool possible = true;
    for (std::size_t b = 0; b < net.num_blocks() && possible; ++b) {
      int trues = 0;
      for (AtomId a : net.block_atoms(b)) trues += v[index(a)];
      if (trues > 1 || (trues == 0 && net.block(b).exactly_one)) possible = false;
    }
    double sum = 0;
    for (std::size_t f = 0; f < net.num_features() && possible; ++f) {
      const GroundFeature& feat = net.feature(f);
      bool sat = true;
      for (std::uint32_t c = feat.clause_begin; c < feat.clause_end && sat; ++c) {
        bool any = false;
        for (Literal l : net.clause(c)) any = any || l.holds(v[index(l.atom())] != 0);
        sat = any;
      }
      if (feat.hard && !sat) possible = false;
      if (!feat.hard && sat) sum += feat.weight;
    }
    if (possible) terms.push_back(sum);
  }
  return log_sum_exp(terms) + net.log_constant();
}

std::vector<std::string> atom_names(const Model& model, const GroundNetwork& net) {
  std::vector<std::string> out;
  for (std::size_t a = 0; a < net.num_atoms(); ++a)
    out.push_back(atom_name(model, net, make_id<AtomId>(a)));
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace ksmc::engine::testing
