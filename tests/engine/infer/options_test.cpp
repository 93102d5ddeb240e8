// Option validation names the bad field; inference refuses invalid options.
#include <gtest/gtest.h>

#include "engine/infer/inference.hpp"
#include "tests/engine/infer/test_networks.hpp"

namespace ksmc::engine {
namespace {

TEST(InferOptions, DefaultsAreValid) {
  EXPECT_EQ(SamplerOptions{}.validate(), "");
  EXPECT_EQ(McSatOptions{}.validate(), "");
  EXPECT_EQ(GibbsOptions{}.validate(), "");
  EXPECT_EQ(MaxWalkSatOptions{}.validate(), "");
  EXPECT_EQ(ExactOptions{}.validate(), "");
}

TEST(InferOptions, ValidationNamesTheField) {
  McSatOptions m;
  m.sampler.target_error = 0;
  EXPECT_EQ(m.validate().rfind("sampler.target_error:", 0), 0u) << m.validate();
  m = {};
  m.sampler.max_samples = 10;
  EXPECT_EQ(m.validate().rfind("sampler.max_samples:", 0), 0u) << m.validate();
  m = {};
  m.sampler.samples = 5;  // a fixed count: the automatic-stop fields are not used
  m.sampler.target_error = 0;
  EXPECT_EQ(m.validate(), "");
  m = {};
  m.sampler.chains = 0;
  EXPECT_EQ(m.validate().rfind("sampler.chains:", 0), 0u);
  m = {};
  m.sampler.threads = 0;  // one per chain, up to the cores
  EXPECT_EQ(m.validate(), "");
  m = {};
  m.sampler.max_rhat = 1.0;
  EXPECT_EQ(m.validate().rfind("sampler.max_rhat:", 0), 0u);
  m = {};
  m.sampler.min_ess = -1;
  EXPECT_EQ(m.validate().rfind("sampler.min_ess:", 0), 0u);
  m = {};
  m.sampler.max_seconds = -1;
  EXPECT_EQ(m.validate().rfind("sampler.max_seconds:", 0), 0u);
  m = {};
  m.temperature = 0;
  EXPECT_EQ(m.validate().rfind("temperature:", 0), 0u);
  m = {};
  m.walksat_probability = 1.5;
  EXPECT_EQ(m.validate().rfind("walksat_probability:", 0), 0u);
  m = {};
  m.walksat_noise = -0.1;
  EXPECT_EQ(m.validate().rfind("walksat_noise:", 0), 0u);
  GibbsOptions g;
  g.sampler.min_samples = 0;
  EXPECT_EQ(g.validate().rfind("sampler.min_samples:", 0), 0u);
  MaxWalkSatOptions w;
  w.tries = 0;
  EXPECT_EQ(w.validate().rfind("tries:", 0), 0u);
  w = {};
  w.noise = 2;
  EXPECT_EQ(w.validate().rfind("noise:", 0), 0u);
  ExactOptions e;
  e.max_component_atoms = 0;
  EXPECT_EQ(e.validate().rfind("max_component_atoms:", 0), 0u);
}

TEST(InferOptions, InvalidOptionsThrow) {
  GroundNetwork net;
  testing::add_atoms(net, 1);
  net.finalize();
  McSatOptions m;
  m.sampler.target_error = -1;
  try {
    infer_mcsat(net, m);
    FAIL();
  } catch (const InferenceError& err) {
    EXPECT_NE(std::string(err.what()).find("sampler.target_error"), std::string::npos);
  }
  MaxWalkSatOptions w;
  w.max_flips = 0;
  EXPECT_THROW(infer_map(net, w), InferenceError);
}

}  // namespace
}  // namespace ksmc::engine
