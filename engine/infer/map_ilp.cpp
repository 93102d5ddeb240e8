// Exact MAP as an integer linear program, solved by GLPK (simplex for the LP relaxation, then
// branch and cut), in the spirit of RockIt's cutting-plane inference (Noessner, Niepert &
// Stuckenschmidt 2013) without the cutting planes: every ground clause is written out at once.
//
// Variables: x_a in {0, 1} per atom; z_f in [0, 1] per soft feature (its "satisfied" indicator).
// Literal terms: x for a positive literal, 1 - x for a negative one; T(c) = sum over clause c.
//   hard clause c:             T(c) >= 1
//   soft feature, w > 0:       z_f <= T(c) for each clause c            (z_f = 1 only if all hold)
//   soft feature, w < 0:       s_c >= each literal term of c, z_f >= sum_c s_c - (k - 1)
//                              (z_f = 1 whenever every clause holds; s_c, z_f continuous)
//   exactly-one / at-most-one block: sum x = 1 / <= 1
// Objective: maximize sum_f w_f z_f, the weight of the satisfied soft features; the cost is the
// total soft weight minus it (as MaxWalkSAT's). The LP relaxation's optimum gives the bound.
#include <chrono>
#include <cmath>
#include <map>
#include <memory>

#include "engine/infer/glpk_api.hpp"
#include "engine/infer/inference.hpp"
#include "engine/infer/world_state.hpp"

namespace ksmc::engine {
namespace {

using infer_detail::GlpkApi;
using infer_detail::WorldState;

class Ilp {
 public:
  explicit Ilp(const GlpkApi& glpk)
      : glpk_(glpk), lp_(glpk.create_prob(), ProblemDeleter{glpk.delete_prob}) {
    glpk_.set_obj_dir(lp_.get(), GLP_MAX);
  }
  glp_prob* get() { return lp_.get(); }

  int add_col(int kind, double lo, double hi, double obj) {
    const int j = glpk_.add_cols(lp_.get(), 1);
    glpk_.set_col_kind(lp_.get(), j, kind);
    glpk_.set_col_bnds(lp_.get(), j, lo == hi ? GLP_FX : GLP_DB, lo, hi);
    glpk_.set_obj_coef(lp_.get(), j, obj);
    return j;
  }
  /// Adds sum coef * col (type GLP_LO / GLP_UP / GLP_FX with bound b).
  void add_row(const std::map<int, double>& terms, int type, double b) {
    const int i = glpk_.add_rows(lp_.get(), 1);
    glpk_.set_row_bnds(lp_.get(), i, type, type == GLP_UP ? 0.0 : b, type == GLP_LO ? 0.0 : b);
    std::vector<int> ind(1, 0);
    std::vector<double> val(1, 0.0);
    for (const auto& [col, coef] : terms) {
      if (coef == 0) continue;
      ind.push_back(col);
      val.push_back(coef);
    }
    glpk_.set_mat_row(lp_.get(), i, static_cast<int>(ind.size() - 1), ind.data(), val.data());
  }

 private:
  struct ProblemDeleter {
    decltype(GlpkApi::delete_prob) del;
    void operator()(glp_prob* p) const { del(p); }
  };
  const GlpkApi& glpk_;
  std::unique_ptr<glp_prob, ProblemDeleter> lp_;
};

// sum of the literal terms of clause c as (coefficients per column, constant).
double clause_terms(const GroundNetwork& net, std::size_t c, const std::vector<int>& col,
                    std::map<int, double>& terms) {
  double constant = 0;
  for (Literal l : net.clause(c)) {
    const int j = col[index(l.atom())];
    if (l.negated()) {
      terms[j] -= 1;
      constant += 1;
    } else {
      terms[j] += 1;
    }
  }
  return constant;
}

struct StopInfo {
  const GlpkApi* glpk;
  const ExactMapOptions* options;
  std::chrono::steady_clock::time_point t0;
  bool cancelled = false;
};

void on_search(glp_tree* tree, void* info) {
  auto* s = static_cast<StopInfo*>(info);
  if (s->options->cancel != nullptr && s->options->cancel->load()) {
    s->cancelled = true;
    s->glpk->ios_terminate(tree);
  }
}

}  // namespace

std::string ExactMapOptions::validate() const {
  if (!std::isfinite(max_seconds) || max_seconds < 0) {
    return "max_seconds: must be >= 0 (0 = no bound)";
  }
  return {};
}

MapResult infer_map_exact(const GroundNetwork& net, const ExactMapOptions& options) {
  if (std::string err = options.validate(); !err.empty()) {
    throw InferenceError("invalid exact MAP options: " + err);
  }
  if (net.evidence_violates_hard()) {
    throw InferenceError("the evidence violates a hard formula: " + net.hard_violation());
  }
  const auto t0 = std::chrono::steady_clock::now();
  const GlpkApi glpk = infer_detail::load_glpk();
  Ilp ilp(glpk);
  std::vector<int> col(net.num_atoms());
  for (std::size_t a = 0; a < net.num_atoms(); ++a) col[a] = ilp.add_col(GLP_BV, 0, 1, 0);
  for (std::size_t f = 0; f < net.num_features(); ++f) {
    const GroundFeature& feat = net.feature(f);
    if (feat.clause_begin == feat.clause_end) continue;  // constant: no atom to choose
    if (feat.hard) {
      for (std::uint32_t c = feat.clause_begin; c < feat.clause_end; ++c) {
        std::map<int, double> terms;
        const double k = clause_terms(net, c, col, terms);
        ilp.add_row(terms, GLP_LO, 1 - k);
      }
      continue;
    }
    if (feat.weight == 0) continue;
    const int z = ilp.add_col(GLP_CV, 0, 1, feat.weight);
    if (feat.weight > 0) {
      for (std::uint32_t c = feat.clause_begin; c < feat.clause_end; ++c) {
        std::map<int, double> terms;
        const double k = clause_terms(net, c, col, terms);
        for (auto& [j, v] : terms) v = -v;
        terms[z] += 1;
        ilp.add_row(terms, GLP_UP, k);  // z - (T(c) - k) <= k
      }
      continue;
    }
    // w < 0: z_f >= sum_c s_c - (k - 1), s_c >= each literal term of clause c.
    std::map<int, double> zrow{{z, 1.0}};
    const auto k = static_cast<double>(feat.clause_end - feat.clause_begin);
    for (std::uint32_t c = feat.clause_begin; c < feat.clause_end; ++c) {
      const int sc = feat.clause_end - feat.clause_begin == 1 ? z : ilp.add_col(GLP_CV, 0, 1, 0);
      for (Literal l : net.clause(c)) {
        const int j = col[index(l.atom())];
        if (l.negated()) {
          ilp.add_row({{sc, 1.0}, {j, 1.0}}, GLP_LO, 1);  // s >= 1 - x
        } else {
          ilp.add_row({{sc, 1.0}, {j, -1.0}}, GLP_LO, 0);  // s >= x
        }
      }
      if (sc != z) zrow[sc] -= 1;
    }
    if (k > 1) ilp.add_row(zrow, GLP_LO, -(k - 1));
  }
  for (std::size_t b = 0; b < net.num_blocks(); ++b) {
    auto atoms = net.block_atoms(b);
    if (atoms.empty()) continue;
    std::map<int, double> terms;
    for (AtomId a : atoms) terms[col[index(a)]] = 1;
    ilp.add_row(terms, net.block(b).exactly_one ? GLP_FX : GLP_UP, 1);
  }

  MapResult result;
  const double total_soft = WorldState(net).total_soft_weight();
  const auto ms_left = [&]() -> int {
    if (options.max_seconds <= 0) return INT_MAX;
    const double left =
        options.max_seconds -
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return static_cast<int>(std::max(1.0, std::min(left * 1000, 2e9)));
  };
  glp_smcp sp;
  glpk.init_smcp(&sp);
  sp.msg_lev = GLP_MSG_OFF;
  sp.tm_lim = ms_left();
  const int lp_status = glpk.simplex(ilp.get(), &sp);
  if (lp_status == 0 && glpk.get_status(ilp.get()) == GLP_NOFEAS) {
    throw InferenceError("no state satisfies the hard formulas (the LP relaxation is infeasible)");
  }
  if (lp_status == 0 && glpk.get_status(ilp.get()) == GLP_OPT) {
    result.lp_bound = std::max(0.0, total_soft - glpk.get_obj_val(ilp.get()));
  }
  StopInfo stop{&glpk, &options, t0};
  glp_iocp ip;
  glpk.init_iocp(&ip);
  ip.msg_lev = GLP_MSG_OFF;
  ip.tm_lim = ms_left();
  ip.cb_func = on_search;
  ip.cb_info = &stop;
  const int ret = lp_status == 0 ? glpk.intopt(ilp.get(), &ip) : lp_status;
  const int mip = glpk.mip_status(ilp.get());
  if (mip == GLP_NOFEAS) {
    throw InferenceError(
        "no state satisfies the hard formulas (the integer program is infeasible)");
  }
  result.optimal = ret == 0 && mip == GLP_OPT;
  result.stopped_early = !result.optimal;
  result.state.assign(net.num_atoms(), 0);
  if (mip == GLP_OPT || mip == GLP_FEAS) {
    for (std::size_t a = 0; a < net.num_atoms(); ++a) {
      result.state[a] = glpk.mip_col_val(ilp.get(), col[a]) > 0.5 ? 1 : 0;
    }
  }
  const StateCost cost = evaluate_state(net, result.state);
  result.cost = cost.cost;
  result.hard_violations = cost.hard_violations;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  result.message = "exact MAP (integer program, GLPK): " + std::to_string(net.num_atoms()) +
                   " atoms, " + std::to_string(glpk.get_num_rows(ilp.get())) + " constraints";
  if (!std::isnan(result.lp_bound)) {
    char buf[120];
    std::snprintf(buf, sizeof buf, "; LP bound %.6g, gap %.6g", result.lp_bound,
                  result.cost - result.lp_bound);
    result.message += buf;
  }
  if (!result.optimal) {
    result.message += stop.cancelled      ? "; stopped early (cancelled), not optimal"
                      : (mip == GLP_FEAS) ? "; stopped early (time bound), not proved optimal"
                                          : "; stopped early (time bound), no state found";
  }
  return result;
}

}  // namespace ksmc::engine
