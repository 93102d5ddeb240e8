// End to end through the library: the Fig. 1 scene, its evidence as a Database, grounded with
// rules/tabletop.mln and solved exactly. The paper's reading of Fig. 1: 6 is a false estimate,
// 5 has something hidden under it (decision threshold 0.6), the others are neither (< 0.4).
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "engine/ground/grounder.hpp"
#include "engine/infer/inference.hpp"
#include "grammar/parse.hpp"
#include "scene/evidence/evidence.hpp"
#include "scene/evidence/rules.hpp"
#include "scene/model/io.hpp"

namespace ksmc::scene {
namespace {

const std::string kRoot = KSMC_SOURCE_DIR;

using Marginals = std::map<std::string, double>;

// Grounds with the query hidden, false and solves exactly; marginals by atom name.
Marginals solve(const engine::Model& model, const engine::Database& db,
                grammar::Diagnostics& diags) {
  std::vector<engine::QueryPattern> query;
  for (const char* name : {"hidden", "false"}) query.push_back({*model.find_predicate(name), {}});
  auto net = engine::ground(model, db, query, {}, diags);
  EXPECT_TRUE(net);
  if (!net) return {};
  const engine::InferenceResult r = engine::infer_exact(*net);
  EXPECT_TRUE(r.converged);
  Marginals out;
  for (std::size_t a = 0; a < net->num_atoms(); ++a) {
    const auto id = engine::make_id<engine::AtomId>(a);
    if (net->is_query(id)) out[engine::atom_name(model, *net, id)] = r.marginals[a];
  }
  return out;
}

// The same through the .db text, as `ksmc scene evidence` then `ksmc infer` do.
Marginals query_marginals_via_text(const std::string& scene_file, const std::string& rules_file) {
  const Scene scene = load_scene(kRoot + "/examples/scenes/" + scene_file);
  grammar::SourceManager sources;
  grammar::Diagnostics diags;
  auto mln = grammar::parse_mln_file(kRoot + "/rules/" + rules_file, sources, diags);
  std::vector<std::string> all;
  for (const auto& p : scene_predicate_registry()) all.push_back(p.name);
  auto db = grammar::parse_db_text(
      "e.db", evidence_db_text(scene, compute_evidence(scene, {}), all), sources, diags);
  EXPECT_TRUE(mln && db && !diags.has_errors()) << diags.render(sources);
  if (!mln || !db) return {};
  auto built = engine::build_model(*mln, {*db}, diags);
  EXPECT_TRUE(built) << diags.render(sources);
  if (!built) return {};
  return solve(built->model, built->databases.at(0), diags);
}

Marginals query_marginals(const std::string& scene_file, const std::string& rules_file) {
  const Scene scene = load_scene(kRoot + "/examples/scenes/" + scene_file);
  grammar::SourceManager sources;
  grammar::Diagnostics diags;
  auto sm = load_scene_rules(kRoot + "/rules/" + rules_file, scene, sources, diags);
  EXPECT_TRUE(sm) << diags.render(sources);
  if (!sm) return {};
  const engine::Database db = evidence_database(*sm, compute_evidence(scene, {}));
  return solve(sm->model, db, diags);
}

TEST(SceneEndToEnd, Fig1FalseAndHidden) {
  for (const char* rules : {"tabletop.mln", "tabletop_soft_core.mln"}) {
    const auto m = query_marginals("fig1.scene.json", rules);
    ASSERT_EQ(m.count("false(6)"), 1u) << rules;
    EXPECT_GT(m.at("false(6)"), 0.6) << rules;
    EXPECT_GT(m.at("hidden(5)"), 0.6) << rules;
    for (const char* o : {"1", "2", "3", "5"})
      EXPECT_LT(m.at(std::string("false(") + o + ")"), 0.4) << rules << " " << o;
    for (const char* o : {"1", "2", "3"})
      EXPECT_LT(m.at(std::string("hidden(") + o + ")"), 0.4) << rules << " " << o;
    EXPECT_NEAR(m.at("false(T)"), 0.0, 1e-12) << rules;   // hard rule r7
    EXPECT_NEAR(m.at("hidden(T)"), 0.0, 1e-12) << rules;  // hard rule r8
  }
}

TEST(SceneEndToEnd, SoftCoreVariantGivesTheSameMarginals) {
  const auto full = query_marginals("fig1.scene.json", "tabletop.mln");
  const auto core = query_marginals("fig1.scene.json", "tabletop_soft_core.mln");
  ASSERT_EQ(full.size(), core.size());
  for (const auto& [atom, p] : full) EXPECT_NEAR(core.at(atom), p, 1e-9) << atom;
}

// evidence_database (library) and evidence_db_text (the .db file) mean the same: closed-world
// scene predicates also without true atoms (lone, stack2: nothing hovers or intersects).
TEST(SceneEndToEnd, DatabaseAndDbTextAgree) {
  for (const char* scene : {"fig1.scene.json", "lone.scene.json", "stack2.scene.json"}) {
    const Marginals a = query_marginals(scene, "tabletop.mln");
    const Marginals b = query_marginals_via_text(scene, "tabletop.mln");
    ASSERT_EQ(a.size(), b.size()) << scene;
    ASSERT_FALSE(a.empty());
    for (const auto& [atom, p] : a) EXPECT_NEAR(b.at(atom), p, 1e-12) << scene << " " << atom;
  }
}

TEST(SceneEndToEnd, SunkBoxIsFalse) {
  const auto m = query_marginals("sunk.scene.json", "tabletop.mln");
  EXPECT_GT(m.at("false(1)"), 0.6);
}

TEST(SceneEndToEnd, StackHasNothingHiddenOrFalse) {
  const auto m = query_marginals("stack2.scene.json", "tabletop.mln");
  for (const auto& [atom, p] : m) EXPECT_LT(p, 0.4) << atom;
}

}  // namespace
}  // namespace ksmc::scene
