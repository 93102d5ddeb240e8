// The samplers on hard, near-deterministic and symmetric models (tests/data/hard/README.md)
// against exact inference. Seeds are fixed, so every check is deterministic.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "engine/infer/inference.hpp"
#include "tests/engine/infer/corpus_run.hpp"

namespace ksmc::engine {
namespace {

using namespace testing;

std::string read(const std::string& name) {
  std::ifstream in(std::string(KSMC_SOURCE_DIR) + "/tests/data/hard/" + name);
  if (!in) throw std::runtime_error("cannot read tests/data/hard/" + name);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::unique_ptr<Run> load_hard(const std::string& model, const std::string& query) {
  return load_text(model + ".mln", read(model + ".mln"), read(model + ".db"), query);
}

double worst_gap(const GroundNetwork& net, const InferenceResult& a, const InferenceResult& b) {
  double worst = 0;
  for (std::size_t i = 0; i < net.num_atoms(); ++i) {
    if (net.is_query(make_id<AtomId>(i))) {
      worst = std::max(worst, std::abs(a.marginals[i] - b.marginals[i]));
    }
  }
  return worst;
}

// Issue #18: at 20,000 MC-SAT samples every seed is within 0.015 of exact (Alchemy: 0.005-0.011;
// ksmc before the tie-group moves: 0.021-0.068).
TEST(HardModels, EntityResolutionMcSatAt20000SamplesWithin0015) {
  auto run = load_hard("er", "SameBib,SameTitle");
  const GroundNetwork& net = *run->net;
  const InferenceResult ex = infer_exact(net);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    McSatOptions o;
    o.sampler.seed = seed;
    o.sampler.samples = 20000;
    o.sampler.exact_below_bits = 0;
    const InferenceResult r = infer_mcsat(net, o);
    EXPECT_LT(worst_gap(net, r, ex), 0.015) << r.message;
  }
}

TEST(HardModels, SamplersMatchExactAtTheirDefaults) {
  struct Case {
    std::string model, query;
  };
  for (const Case& c :
       {Case{"er", "SameBib,SameTitle"}, Case{"symmetric_friends", "Friends,Smokes,Cancer"}}) {
    SCOPED_TRACE(c.model);
    auto run = load_hard(c.model, c.query);
    const GroundNetwork& net = *run->net;
    const InferenceResult ex = infer_exact(net);
    McSatOptions m;
    m.sampler.exact_below_bits = 0;
    m.sampler.chains = 4;  // as ksmc infer
    m.sampler.seed = 2026;
    const InferenceResult rm = infer_mcsat(net, m);
    EXPECT_LT(worst_gap(net, rm, ex), 0.02) << rm.message;
    EXPECT_TRUE(rm.converged) << rm.message;
    GibbsOptions g;
    g.sampler = m.sampler;
    const InferenceResult rg = infer_gibbs(net, g);
    EXPECT_LT(worst_gap(net, rg, ex), 0.02) << rg.message;
    EXPECT_TRUE(rg.converged) << rg.message;
    EXPECT_NE(rm.message.find("tied by hard formulas"), std::string::npos) << rm.message;
  }
}

}  // namespace
}  // namespace ksmc::engine
