// "MC-SAT and Gibbs match exact within 0.02 at default settings", with every component sampled
// (exact_below_bits = 0, which disables the exact solving of small components) and every other
// option at its default: the automatic sample count, which stops each chain once the batch-means
// standard error of every sampled query marginal is at most 0.005 (SamplerOptions::target_error).
// 0.02 is then four standard errors: under the normal approximation each marginal is within 0.02
// of its limit with probability 0.99994, and all of the ~330 marginals checked here with
// probability about 0.98 (batch-means errors are themselves estimates, so the real figure is a
// little lower). The seeds are fixed, so the test is deterministic.
//
// MC-SAT mixes slowly where attractive or near-deterministic couplings make the slice a set of
// clusters that SampleSAT's local moves cross rarely (the 4x4 grid, the strong chain, one random
// network): there the chain stops at max_samples (200,000) with a standard error of 0.0055-0.0065,
// which still puts 0.02 at three standard errors (0.997 per marginal), and says so in its message.
//
// Gibbs is not checked where hard formulas cut the states apart so that single-variable moves
// cannot cross (a <=> b, EXIST with pairwise exclusion): it is not ergodic there, which R-hat over
// several chains detects (tests/engine/infer/chains_test.cpp); MC-SAT is.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <sstream>

#include "engine/infer/inference.hpp"
#include "tests/engine/infer/corpus_run.hpp"
#include "tests/engine/infer/sampler_models.hpp"

namespace ksmc::engine {
namespace {

using namespace testing;

constexpr double kTolerance = 0.02;

struct Case {
  std::string name;
  std::function<GroundNetwork()> make;
  bool gibbs_ergodic = true;
};

GroundNetwork corpus(const std::string& mln, const std::string& db, const std::string& query) {
  return *load(mln, db, query)->net;
}

// A 6-object scene for the paper's table-top rules: the table T; A stable on T, B stable on A;
// C on T but not stable; D stable on T with E intersecting it; E higher than D. The observed
// predicates are closed-world evidence; supportive, supported, hidden and false are queried.
GroundNetwork tabletop_scene() {
  const std::string db = R"(table(T)
stable(T)
stable(A)
stable(B)
stable(D)
stable(E)
contact(A, T)
contact(T, A)
contact(B, A)
contact(A, B)
contact(C, T)
contact(T, C)
contact(D, T)
contact(T, D)
intersect(D, E)
intersect(E, D)
higher(A, T)
higher(B, A)
higher(B, T)
higher(C, T)
higher(D, T)
higher(E, T)
higher(E, D)
!hover(T)
!hover(A)
!hover(B)
!hover(C)
!hover(D)
!hover(E)
)";
  const std::string path = std::string(KSMC_SOURCE_DIR) + "/rules/tabletop.mln";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream text;
  text << in.rdbuf();
  return *load_text(path, text.str(), db, "supportive,supported,hidden,false")->net;
}

std::vector<Case> cases() {
  const std::string dist = "lomrf/Examples/Inference/distributions/";
  return {
      {"unit", [] { return unit_network(1.5); }},
      {"exactly-one block", [] { return block_network(true); }},
      {"at-most-one block", [] { return block_network(false); }},
      {"<=> hard", equivalence_network, false},
      {"EXIST exactly one", exist_exactly_one_network, false},
      {"hard a v b v c", hard_or_network},
      {"grid", grid_network},
      {"strong chain", strong_chain_network},
      {"random, hard clauses and a block", [] { return random_network(11, 10, 20, 3, 3, true); }},
      {"random, at-most-one block", [] { return random_network(12, 12, 24, 0, 4, false); }},
      {"probcog smokers",
       [] {
         return corpus("probcog/test_smokers/wts.smoking.mln",
                       "probcog/test_smokers/smoking-test-peopleonly.db", "Smokes,Cancer");
       }},
      {"lomrf binomial", [dist] { return corpus(dist + "binomial.mln", "", "Heads"); }},
      {"lomrf multinomial", [dist] { return corpus(dist + "multinomial.mln", "", "Outcome"); },
       false},
      {"tuffy smoke",
       [] { return corpus("tuffy/smoke/prog.mln", "tuffy/smoke/evidence.db", "Cancer"); }},
      {"table-top rules, 6 objects", tabletop_scene},
  };
}

TEST(InferDefaults, McSatWithinTolerancePerModel) {
  int capped = 0;
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    GroundNetwork net = c.make();
    InferenceResult ex = infer_exact(net);
    McSatOptions o;
    o.sampler.exact_below_bits = 0;
    o.sampler.seed = 2026;
    InferenceResult r = infer_mcsat(net, o);
    double worst = 0;
    for (std::size_t a = 0; a < net.num_atoms(); ++a) {
      worst = std::max(worst, std::abs(r.marginals[a] - ex.marginals[a]));
    }
    EXPECT_LT(worst, kTolerance) << r.message;
    EXPECT_GE(r.samples, 1000u);
    if (r.samples < o.sampler.max_samples) {
      EXPECT_LE(r.max_std_error, 0.005 + 1e-12) << r.message;
    } else {
      // The cap: the error target was not reached (and the message says so).
      EXPECT_NE(r.message.find("convergence criteria not met"), std::string::npos) << r.message;
      EXPECT_LT(r.max_std_error, 0.007) << r.message;
      ++capped;
    }
  }
  // grid, strong chain and the random network with an at-most-one block: see the top.
  // A fourth model reaches the cap since the hard-tied block moves (its error still within 0.02).
  EXPECT_LE(capped, 4);
}

TEST(InferDefaults, GibbsWithinTolerancePerModel) {
  for (const Case& c : cases()) {
    if (!c.gibbs_ergodic) continue;
    SCOPED_TRACE(c.name);
    GroundNetwork net = c.make();
    InferenceResult ex = infer_exact(net);
    GibbsOptions o;
    o.sampler.exact_below_bits = 0;
    o.sampler.seed = 2026;
    InferenceResult r = infer_gibbs(net, o);
    double worst = 0;
    for (std::size_t a = 0; a < net.num_atoms(); ++a) {
      worst = std::max(worst, std::abs(r.marginals[a] - ex.marginals[a]));
    }
    EXPECT_LT(worst, kTolerance) << r.message;
    EXPECT_LE(r.max_std_error, 0.005 + 1e-12) << r.message;
  }
}

TEST(InferDefaults, ExplicitSampleCountIsHonouredExactly) {
  GroundNetwork net = grid_network();
  McSatOptions o;
  o.sampler.exact_below_bits = 0;
  o.sampler.samples = 1234;
  o.sampler.chains = 2;
  EXPECT_EQ(infer_mcsat(net, o).samples, 2468u);
}

TEST(InferDefaults, AutomaticStopRespectsItsBounds) {
  GroundNetwork net = grid_network();
  McSatOptions o;
  o.sampler.exact_below_bits = 0;
  o.sampler.min_samples = 400;
  o.sampler.max_samples = 600;
  o.sampler.target_error = 1e-9;  // unreachable: stops at max_samples
  EXPECT_EQ(infer_mcsat(net, o).samples, 600u);
  o.sampler.target_error = 0.5;  // reached at once: stops at min_samples (a multiple of 4 batches)
  o.sampler.min_ess = 0;         // (400 samples cannot have an ESS of 400 unless independent)
  InferenceResult r = infer_mcsat(net, o);
  EXPECT_GE(r.samples, 400u);
  EXPECT_LE(r.samples, 440u);
}

}  // namespace
}  // namespace ksmc::engine
