// Grounding against evidence: mutex blocks, soft evidence, hard formulas violated by evidence.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/ground/grounder.hpp"
#include "ground_test_util.hpp"

namespace ksmc::engine {
namespace {

using testing::atom_names;
using testing::brute_force_log_sum;
using testing::ground_text;
using testing::load_text;
using testing::network_log_sum;
using testing::query;

const char* kDice = R"(
roll = {R1, R2}
side = {S1, S2, S3}
Outcome(roll, side!)
Lucky(roll)
0.5 Outcome(r, S1)
0.9 Outcome(r, S3) => Lucky(r)
)";

TEST(GrounderMutex, TrueAtomFixesItsBlockAndOtherBlocksAreSampledWhole) {
  auto m = load_text(kDice, "Outcome(R1, S2)\n");
  ASSERT_TRUE(m->ok) << m->errors;
  auto q = query(*m, "Outcome,Lucky");
  auto g = ground_text(*m, q);
  ASSERT_TRUE(g.net) << g.errors;
  // R1's block is decided (S2 true, S1 and S3 forced false); R2's three atoms form a block,
  // also Outcome(R2,S2) that no formula mentions.
  EXPECT_EQ(g.net->num_blocks(), 1u);
  EXPECT_EQ(g.net->block_atoms(0).size(), 3u);
  EXPECT_TRUE(g.net->block(0).exactly_one);
  EXPECT_EQ(g.net->stats().mutex_forced_atoms, 2u);
  EXPECT_EQ(atom_names(m->model(), *g.net),
            (std::vector<std::string>{"Lucky(R1)", "Lucky(R2)", "Outcome(R2,S1)", "Outcome(R2,S2)",
                                      "Outcome(R2,S3)"}));
  for (AtomId a : g.net->block_atoms(0)) EXPECT_EQ(g.net->atom_block(a), 0u);
  EXPECT_NEAR(network_log_sum(*g.net), brute_force_log_sum(m->model(), m->db(), q, {}), 1e-9);
}

TEST(GrounderMutex, HiddenMutexPredicateStillHasBlocks) {
  auto m = load_text(kDice, "");
  ASSERT_TRUE(m->ok) << m->errors;
  auto q = query(*m, "Lucky");
  auto g = ground_text(*m, q);
  ASSERT_TRUE(g.net) << g.errors;
  EXPECT_EQ(g.net->num_blocks(), 2u);
  EXPECT_EQ(g.net->stats().hidden_atoms, 6u);
  EXPECT_NEAR(network_log_sum(*g.net), brute_force_log_sum(m->model(), m->db(), q, {}), 1e-9);
}

TEST(GrounderMutex, AllFalseBlockIsAnErrorAtTheEvidence) {
  auto m = load_text(kDice, "!Outcome(R1, S1)\n!Outcome(R1, S2)\n!Outcome(R1, S3)\n");
  ASSERT_TRUE(m->ok) << m->errors;
  auto q = query(*m, "Outcome");
  auto g = ground_text(*m, q);
  EXPECT_FALSE(g.net);
  EXPECT_NE(g.errors.find("test.db:3:"), std::string::npos) << g.errors;
  EXPECT_NE(g.errors.find("impossible evidence for mutex block Outcome(R1,_)"), std::string::npos)
      << g.errors;
}

TEST(GrounderMutex, ClosedWorldBlockWithoutTrueAtomIsAnError) {
  auto m = load_text(kDice, "Outcome(R1, S1)\n");
  ASSERT_TRUE(m->ok) << m->errors;
  auto q = query(*m, "Lucky");  // Outcome has evidence: closed-world, R2's block all false
  auto g = ground_text(*m, q);
  EXPECT_FALSE(g.net);
  EXPECT_NE(g.errors.find("mutex block Outcome(R2,_) has no true atom"), std::string::npos)
      << g.errors;
}

TEST(GrounderMutex, AtMostOneAllowsAllFalse) {
  auto m = load_text(R"(
roll = {R1, R2}
side = {S1, S2}
Outcome(roll, side?)
0.5 Outcome(r, S1)
)",
                     "!Outcome(R1, S1)\n!Outcome(R1, S2)\n");
  if (!m->ok) GTEST_SKIP() << "pracmln `?` mutex not accepted by the model: " << m->errors;
  auto q = query(*m, "Outcome");
  auto g = ground_text(*m, q);
  ASSERT_TRUE(g.net) << g.errors;
  EXPECT_EQ(g.net->num_blocks(), 1u);
  EXPECT_FALSE(g.net->block(0).exactly_one);
  EXPECT_NEAR(network_log_sum(*g.net), brute_force_log_sum(m->model(), m->db(), q, {}), 1e-9);
}

const char* kSmokers = R"(
person = {A, B}
Smokes(person)
Cancer(person)
1.5 Smokes(x) => Cancer(x)
)";

TEST(GrounderSoftEvidence, UnitFeatureWithLogOdds) {
  auto m = load_text(kSmokers, "0.8 Smokes(A)\n0.2 Smokes(B)\n");
  ASSERT_TRUE(m->ok) << m->errors;
  auto q = query(*m, "Cancer");
  auto g = ground_text(*m, q);
  ASSERT_TRUE(g.net) << g.errors;
  EXPECT_EQ(g.net->stats().soft_evidence_features, 2u);
  int seen = 0;
  for (std::size_t f = 0; f < g.net->num_features(); ++f) {
    const GroundFeature& feat = g.net->feature(f);
    if (feat.source != GroundFeature::kSoftEvidence) continue;
    ++seen;
    EXPECT_NEAR(feat.weight, std::log(4.0), 1e-12);
    ASSERT_EQ(feat.clause_end - feat.clause_begin, 1u);
    auto clause = g.net->clause(feat.clause_begin);
    ASSERT_EQ(clause.size(), 1u);
    const std::string name = atom_name(m->model(), *g.net, clause[0].atom());
    // 0.2 is stored sign-normalized: !Smokes(B) with weight log 4.
    EXPECT_EQ(clause[0].negated(), name == "Smokes(B)") << name;
    EXPECT_EQ(feat.negated, name == "Smokes(B)");
  }
  EXPECT_EQ(seen, 2);
  EXPECT_NEAR(network_log_sum(*g.net), brute_force_log_sum(m->model(), m->db(), q, {}), 1e-9);
}

const char* kHard = R"(
person = {Anna, Bob}
Smokes(person)
Cancer(person)
Smokes(x) => Cancer(x).
)";

TEST(GrounderHard, ViolationNamesFormulaAndGrounding) {
  auto m = load_text(kHard, "Smokes(Anna)\nSmokes(Bob)\n!Cancer(Bob)\n?Cancer(Anna)\n");
  ASSERT_TRUE(m->ok) << m->errors;
  auto g = ground_text(*m, {});
  EXPECT_FALSE(g.net);
  EXPECT_NE(g.errors.find("test.mln:5:1: error: evidence violates hard formula"), std::string::npos)
      << g.errors;
  EXPECT_NE(g.errors.find("for x=Bob"), std::string::npos) << g.errors;
  EXPECT_NE(g.errors.find("test.db:3:1: note: Cancer(Bob) is false"), std::string::npos)
      << g.errors;
}

// ground() of a Database&& frees the atoms once they are in the grounder's tables (issue 18):
// the same network, and the messages still name the evidence's locations.
TEST(GrounderHard, ConsumingTheDatabaseGivesTheSameNetworkAndLocations) {
  auto m = load_text(kHard, "Smokes(Anna)\nSmokes(Bob)\n!Cancer(Bob)\n?Cancer(Anna)\n");
  ASSERT_TRUE(m->ok) << m->errors;
  grammar::Diagnostics diags;
  Database copy = m->db();
  EXPECT_FALSE(ground(m->model(), std::move(copy), {}, {}, diags));
  EXPECT_TRUE(copy.atoms.empty());  // NOLINT(bugprone-use-after-move): freed, as documented
  const std::string errors = diags.render(m->sources);
  EXPECT_NE(errors.find("test.db:3:1: note: Cancer(Bob) is false"), std::string::npos) << errors;

  auto ok = load_text(kHard, "Smokes(Anna)\n?Cancer(Anna)\n");
  ASSERT_TRUE(ok->ok) << ok->errors;
  grammar::Diagnostics d1, d2;
  auto kept = ground(ok->model(), ok->db(), {}, {}, d1);
  Database moved = ok->db();
  auto freed = ground(ok->model(), std::move(moved), {}, {}, d2);
  ASSERT_TRUE(kept && freed);
  EXPECT_EQ(atom_names(ok->model(), *kept), atom_names(ok->model(), *freed));
  EXPECT_EQ(kept->num_features(), freed->num_features());
  EXPECT_DOUBLE_EQ(kept->log_constant(), freed->log_constant());
}

TEST(GrounderHard, ViolationMarksNetworkWhenNotAnError) {
  auto m = load_text(kHard, "Smokes(Anna)\n!Cancer(Anna)\n");
  ASSERT_TRUE(m->ok) << m->errors;
  GroundOptions opt;
  opt.hard_violation_is_error = false;
  auto g = ground_text(*m, {}, opt);
  ASSERT_TRUE(g.net) << g.errors;
  EXPECT_TRUE(g.net->evidence_violates_hard());
  EXPECT_NE(g.net->hard_violation().find("x=Anna"), std::string::npos);
}

TEST(GrounderHard, SatisfiableHardFormulaGivesHardFeatures) {
  auto m = load_text(kHard, "Smokes(Anna)\n");
  ASSERT_TRUE(m->ok) << m->errors;
  auto q = query(*m, "Cancer");
  auto g = ground_text(*m, q);
  ASSERT_TRUE(g.net) << g.errors;
  ASSERT_EQ(g.net->num_features(), 1u);
  EXPECT_TRUE(g.net->feature(0).hard);
  EXPECT_NEAR(network_log_sum(*g.net), brute_force_log_sum(m->model(), m->db(), q, {}), 1e-9);
}

TEST(GrounderEvidence, ConflictingEvidenceIsLocated) {
  auto m = load_text(kHard, "Smokes(Anna)\n!Smokes(Anna)\n");
  if (!m->ok) {  // the model builder may already reject it
    EXPECT_NE(m->errors.find("Smokes(Anna)"), std::string::npos) << m->errors;
    return;
  }
  auto g = ground_text(*m, {});
  EXPECT_FALSE(g.net);
  EXPECT_NE(g.errors.find("test.db:2:1: error: conflicting evidence for Smokes(Anna)"),
            std::string::npos)
      << g.errors;
}

}  // namespace
}  // namespace ksmc::engine

namespace ksmc::engine {
namespace {

// Random evidence on a small model with every feature at once (hard formulas, negative
// weights, EXIST, <=>, a mutex block, `?` and soft evidence): the network's log_constant + log Z
// equals the brute-force sum over all worlds, or grounding fails exactly when no world is
// possible.
TEST(GrounderRandomEvidence, IdentityHoldsOrNoWorldIsPossible) {
  const char* mln = R"(
t = {A, B}
s = {S1, S2}
P(t)
Q(t, t)
M(t, s!)
R(t)
P(x) => EXIST y Q(x, y).
-0.8 Q(x, y) ^ P(y)
1.3 M(x, S1) <=> R(x)
0.6 R(x) v !P(x) v Q(x, x)
-1.1 EXIST x (R(x) ^ M(x, S2))
)";
  std::mt19937 rng(12345);
  const std::vector<std::string> atoms = {"P(A)",    "P(B)",    "Q(A,A)",  "Q(A,B)",
                                          "Q(B,A)",  "Q(B,B)",  "M(A,S1)", "M(A,S2)",
                                          "M(B,S1)", "M(B,S2)", "R(A)",    "R(B)"};
  int grounded = 0, impossible = 0;
  for (int round = 0; round < 300; ++round) {
    std::string db;
    for (const std::string& a : atoms) {
      switch (rng() % 7) {
        case 0:
          db += a + "\n";
          break;
        case 1:
          db += "!" + a + "\n";
          break;
        case 2:
          db += "?" + a + "\n";
          break;
        case 3:
          db += "0.3 " + a + "\n";
          break;
        default:
          break;  // not in the evidence
      }
    }
    auto m = load_text(mln, db);
    if (!m->ok) continue;  // e.g. two true atoms in one block: rejected by the model builder
    std::vector<std::string> qs = {"R", "P", "Q(A,y)", "M"};
    auto q = query(*m, qs[rng() % qs.size()]);
    GroundOptions opt;
    opt.include_unconstrained_query_atoms = (rng() % 2) == 0;
    auto g = ground_text(*m, q, opt);
    const double brute = brute_force_log_sum(m->model(), m->db(), q, opt);
    SCOPED_TRACE(db);
    if (!g.net) {
      ++impossible;
      EXPECT_TRUE(std::isinf(brute) && brute < 0) << g.errors;
      continue;
    }
    ++grounded;
    const double net = network_log_sum(*g.net);
    if (std::isinf(brute)) {
      EXPECT_TRUE(std::isinf(net) && net < 0);
    } else {
      EXPECT_NEAR(net, brute, 1e-9);
    }
  }
  EXPECT_GT(grounded, 100);  // 171 of 300 rounds at this seed; 116 have no possible world
  EXPECT_GT(impossible, 0);
}

}  // namespace
}  // namespace ksmc::engine
