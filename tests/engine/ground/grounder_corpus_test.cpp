// Grounding public models with known ground networks or counts (corpus/*/REFERENCE.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "engine/ground/grounder.hpp"
#include "engine/model/normal_form.hpp"
#include "ground_test_util.hpp"

namespace ksmc::engine {
namespace {

using testing::ground_text;
using testing::load_files;
using testing::network_log_sum;
using testing::query;

const std::string kData = std::string(KSMC_SOURCE_DIR) + "/tests/engine/ground/data/";
const std::string kCorpus = std::string(KSMC_SOURCE_DIR) + "/tests/data/corpus/";

/// Alchemy-2's groundtruthN.txt: line 1 the number of ground atoms; line 2 the 0-based indices
/// of the (true) evidence atoms or NOEVIDENCE; line 3 the number of formulas and their weights;
/// then per formula the number of groundings and one line per grounding with 1-based signed
/// atom indices (groundtruth9xx.txt, a disabled test upstream, has another format: 0-based
/// indices, no counts; it is not used). Returns log Z over the non-evidence atoms and the number of
/// groundings that the evidence does not satisfy.
struct Reference {
  std::size_t atoms = 0, evidence = 0, open_groundings = 0;
  double log_z = 0;
};

Reference read_groundtruth(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  Reference r;
  std::getline(in, line);
  r.atoms = std::stoul(line);
  std::getline(in, line);
  std::set<int> evidence;
  if (line.find("NOEVIDENCE") == std::string::npos) {
    std::istringstream ss(line);
    for (int i; ss >> i;) evidence.insert(i + 1);
  }
  r.evidence = evidence.size();
  std::getline(in, line);
  std::istringstream ws(line);
  std::size_t nformulas = 0;
  ws >> nformulas;
  std::vector<double> weights(nformulas);
  for (double& w : weights) ws >> w;
  std::vector<std::pair<double, std::vector<int>>> clauses;
  for (std::size_t f = 0; f < nformulas; ++f) {
    std::getline(in, line);
    const std::size_t n = std::stoul(line);
    for (std::size_t g = 0; g < n; ++g) {
      std::getline(in, line);
      std::istringstream ls(line);
      std::vector<int> lits;
      for (int l; ls >> l;) lits.push_back(l);
      clauses.emplace_back(weights[f], lits);
      bool sat = false, open = false;
      for (int l : lits) {  // p v !p (x = y) is always true: ksmc drops it as true
        if (std::find(lits.begin(), lits.end(), -l) != lits.end()) sat = true;
        if (evidence.count(std::abs(l)) != 0) {
          sat = sat || l > 0;
        } else {
          open = true;
        }
      }
      if (!sat && open) ++r.open_groundings;
    }
  }
  std::vector<int> unknown;
  for (int a = 1; a <= static_cast<int>(r.atoms); ++a) {
    if (evidence.count(a) == 0) unknown.push_back(a);
  }
  std::vector<double> terms;
  std::vector<int> value(r.atoms + 1, 1);
  for (std::uint64_t s = 0; s < (std::uint64_t{1} << unknown.size()); ++s) {
    for (std::size_t i = 0; i < unknown.size(); ++i) value[unknown[i]] = (s >> i) & 1;
    double sum = 0;
    for (const auto& [w, lits] : clauses) {
      bool sat = false;
      for (int l : lits) sat = sat || (value[std::abs(l)] == 1) == (l > 0);
      if (sat) sum += w;
    }
    terms.push_back(sum);
  }
  double m = *std::max_element(terms.begin(), terms.end()), acc = 0;
  for (double t : terms) acc += std::exp(t - m);
  r.log_z = m + std::log(acc);
  return r;
}

class LiftedAutotest : public ::testing::TestWithParam<std::string> {};

TEST_P(LiftedAutotest, MatchesAlchemyGroundNetwork) {
  const std::string t = GetParam();
  auto m = load_files(kData + "lifted/test" + t + ".mln", kData + "lifted/test" + t + ".db");
  ASSERT_TRUE(m->ok) << m->errors;
  // Alchemy's lifted tests treat every predicate as open-world (evidence atoms true, the rest
  // unknown).
  GroundOptions opt;
  for (std::size_t p = 0; p < m->model().predicates.size(); ++p) {
    opt.open_world.push_back(make_id<PredId>(p));
  }
  auto g = ground_text(*m, {}, opt);
  ASSERT_TRUE(g.net) << g.errors;
  const Reference ref = read_groundtruth(kData + "lifted/groundtruth" + t + ".txt");
  const GroundStats& st = g.net->stats();
  EXPECT_DOUBLE_EQ(static_cast<double>(g.net->num_atoms()) + st.unconstrained_atoms_outside,
                   static_cast<double>(ref.atoms - ref.evidence));
  std::uint64_t features = 0;
  for (auto f : st.features_per_formula) features += f;
  EXPECT_EQ(features, ref.open_groundings);
  EXPECT_NEAR(network_log_sum(*g.net), ref.log_z, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Alchemy2, LiftedAutotest,
                         ::testing::Values("1", "2", "3", "4", "5", "6", "7", "8", "9"));

/// Marginals of the network's atoms by enumeration (no blocks, no hard features needed here).
std::vector<double> marginals(const GroundNetwork& net) {
  const std::size_t n = net.num_atoms();
  std::vector<double> p(n, 0);
  double z = 0;
  for (std::uint64_t s = 0; s < (std::uint64_t{1} << n); ++s) {
    double w = 0;
    for (std::size_t f = 0; f < net.num_features(); ++f) {
      const GroundFeature& feat = net.feature(f);
      bool sat = true;
      for (std::uint32_t c = feat.clause_begin; c < feat.clause_end; ++c) {
        bool any = false;
        for (Literal l : net.clause(c)) any = any || l.holds(((s >> index(l.atom())) & 1) != 0);
        sat = sat && any;
      }
      if (sat) w += feat.weight;
    }
    z += std::exp(w);
    for (std::size_t a = 0; a < n; ++a) {
      if ((s >> a) & 1) p[a] += std::exp(w);
    }
  }
  for (double& x : p) x /= z;
  return p;
}

TEST(GrounderCorpus, SmokingCwinsorExactMarginalsBothSemantics) {
  // corpus/alchemy/REFERENCE.md: exact enumeration gives Smokes(Chris), Smokes(Daniel) =
  // 0.832018 / 0.720472 with formula-level weights and 0.689974 / 0.572181 with Alchemy's
  // clause-level split (Alchemy's MC-SAT: 0.69518 / 0.576742).
  const std::string dir = kCorpus + "alchemy/smoking_cwinsor/";
  auto m = load_files(dir + "smoking.mln", dir + "smoking-train.db");
  ASSERT_TRUE(m->ok) << m->errors;
  auto q = query(*m, "Smokes");
  const Model split = split_weights_over_clauses(m->model());
  const std::vector<std::pair<const Model*, std::vector<double>>> cases = {
      {&m->model(), {0.832018, 0.720472}}, {&split, {0.689974, 0.572181}}};
  for (const auto& [model, want] : cases) {
    grammar::Diagnostics diags;
    auto net = ground(*model, m->db(), q, {}, diags);
    ASSERT_TRUE(net);
    ASSERT_EQ(net->num_atoms(), 2u);
    EXPECT_EQ(atom_name(*model, *net, make_id<AtomId>(0)), "Smokes(Chris)");
    const auto p = marginals(*net);
    EXPECT_NEAR(p[0], want[0], 1e-6);
    EXPECT_NEAR(p[1], want[1], 1e-6);
  }
}

TEST(GrounderCorpus, TuffySmokeCounts) {
  const std::string dir = kCorpus + "tuffy/smoke/";
  auto m = load_files(dir + "prog.mln", dir + "evidence.db");
  ASSERT_TRUE(m->ok) << m->errors;
  auto q = query(*m, "Cancer");
  // Alchemy's world assumption: Smokes has evidence, so it is closed-world; only the two
  // groundings of !Smokes(a1) v Cancer(a1) with a1 = Anna, Edward stay (unit clauses).
  auto g = ground_text(*m, q);
  ASSERT_TRUE(g.net) << g.errors;
  EXPECT_EQ(g.net->num_clauses(), 2u);
  EXPECT_EQ(g.net->num_atoms(), 6u);  // all Cancer atoms are reported
  // Tuffy's own semantics keeps Smokes open-world. Without Tuffy's query-relevance pruning
  // (its test expects 6 atoms / 6 clauses after pruning) the network has the 11 clauses over
  // 10 atoms of the corpus REFERENCE.md (6 Cancer, 4 unknown Smokes).
  GroundOptions opt;
  opt.open_world = {*m->model().find_predicate("Smokes")};
  auto g2 = ground_text(*m, q, opt);
  ASSERT_TRUE(g2.net) << g2.errors;
  EXPECT_EQ(g2.net->num_clauses(), 11u);
  EXPECT_EQ(g2.net->num_features(), 11u);
  EXPECT_EQ(g2.net->num_atoms(), 10u);
}

TEST(GrounderCorpus, TuffyToyCounts) {
  // corpus/tuffy/REFERENCE.md's naive count is 12 clauses over 7 atoms. Of those 12, the 4 with
  // a1 = a2 contain !Friends(a2,a3) v Friends(a2,a3) (a tautology), which ksmc drops as true:
  // 8 remain (27 groundings: 9 with a2 = a3 true by mySame, 6 by Friends evidence, 4 tautologies).
  const std::string dir = kCorpus + "tuffy/toy/";
  auto m = load_files(dir + "toyprog.mln", dir + "toyevidence.db");
  ASSERT_TRUE(m->ok) << m->errors;
  auto q = query(*m, "Friends");
  auto g = ground_text(*m, q);
  ASSERT_TRUE(g.net) << g.errors;
  EXPECT_EQ(g.net->num_clauses(), 8u);
  EXPECT_EQ(g.net->num_atoms(), 7u);
  EXPECT_DOUBLE_EQ(g.net->stats().true_by_evidence_per_formula[0], 19);
  EXPECT_NEAR(network_log_sum(*g.net), testing::brute_force_log_sum(m->model(), m->db(), q, {}),
              1e-9);
}

TEST(GrounderCorpus, TestUniversityBigGroundsByJoins) {
  const std::string dir = kCorpus + "lomrf/Unit_Tests/";
  auto m = load_files(dir + "TestUniversityBIG.mln", dir + "TestUniversityEvidence_BIG.db");
  ASSERT_TRUE(m->ok) << m->errors;
  auto q = query(*m, "AdvisedBy");
  GroundOptions opt;
  opt.include_unconstrained_query_atoms = false;  // 10^8 AdvisedBy atoms otherwise
  const auto t0 = std::chrono::steady_clock::now();
  auto g = ground_text(*m, q, opt);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(g.net) << g.errors;
  // Counted independently (a Python join over the .db): 1,000 bindings of
  // TA(x,z) ^ Prof(z) ^ SameGroup(y,z) ^ Prof(y) ^ GradStudent(x), each leaving the hard unit
  // clause AdvisedBy(x,y), 1,000 distinct atoms. Naive enumeration would be 10^12.
  EXPECT_EQ(g.net->num_features(), 1000u);
  EXPECT_EQ(g.net->num_clauses(), 1000u);
  EXPECT_EQ(g.net->num_atoms(), 1000u);
  EXPECT_DOUBLE_EQ(g.net->stats().groundings_per_formula[0], 1e12);
  EXPECT_LT(seconds, 5.0);
}

}  // namespace
}  // namespace ksmc::engine
