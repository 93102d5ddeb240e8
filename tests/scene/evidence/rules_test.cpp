// Tests of scene/evidence/rules.cpp: the registry, binding rules/tabletop.mln to a scene,
// declaration errors, the evidence database and .db text.
#include "scene/evidence/rules.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "grammar/parse.hpp"
#include "scene/model/io.hpp"

namespace ksmc::scene {
namespace {

const std::string kRoot = KSMC_SOURCE_DIR;

Scene two_box_scene() {
  return parse_scene(R"({"objects": [
    {"id": "1", "frame": "table", "half_extents": [0.05, 0.05, 0.05],
     "pose": {"q_wxyz": [1, 0, 0, 0], "t": [0, 0, 0.05]}},
    {"id": "top-box", "frame": "table", "half_extents": [0.03, 0.03, 0.03],
     "pose": {"q_wxyz": [1, 0, 0, 0], "t": [0, 0, 0.13]}}]})",
                     "two.json");
}

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("ksmc_rules_test_" + name);
  std::ofstream(path) << text;
  return path.string();
}

TEST(SceneRegistry, SixPredicatesWithArities) {
  const auto& r = scene_predicate_registry();
  ASSERT_EQ(r.size(), 6u);
  EXPECT_EQ(r[0].name, "stable");
  EXPECT_EQ(r[2].name, "contact");
  EXPECT_EQ(r[2].arity, 2u);
  EXPECT_EQ(r[5].name, "higher");
}

TEST(LoadSceneRules, TabletopBindsTheBodies) {
  const Scene scene = two_box_scene();
  grammar::SourceManager sources;
  grammar::Diagnostics diags;
  auto sm = load_scene_rules(kRoot + "/rules/tabletop.mln", scene, sources, diags);
  ASSERT_TRUE(sm) << diags.render(sources);
  EXPECT_EQ(sm->body_constants.size(), 3u);
  EXPECT_EQ(sm->model.constants.name(sm->body_constants[2]), "Top_box");
  EXPECT_EQ(sm->evidence_preds.size(), 6u);
  EXPECT_EQ(sm->query_preds.size(), 4u);
  EXPECT_EQ(sm->model.type(sm->object_type).name, "object");
  EXPECT_EQ(sm->model.type(sm->object_type).domain.size(), 3u);
  EXPECT_EQ(sm->model.formulas.size(), 16u);

  const SceneEvidence ev = compute_evidence(scene, {});
  const engine::Database db = evidence_database(*sm, ev);
  EXPECT_EQ(db.declared_closed.size(), 6u);
  // table(T); stable x3; contact T-1, 1-T, 1-Top, Top-1; higher 1>T, Top>T, Top>1.
  EXPECT_EQ(db.atoms.size(), 1u + 3u + 4u + 3u);
  for (const auto& a : db.atoms) EXPECT_EQ(a.truth, engine::EvidenceAtom::Truth::True);
}

TEST(LoadSceneRules, WrongArityIsALocatedError) {
  const std::string path = write_temp("arity.mln",
                                      "stable(object)\ncontact(object)\n"
                                      "hidden(object)\n1 contact(x) => hidden(x)\n");
  grammar::SourceManager sources;
  grammar::Diagnostics diags;
  EXPECT_FALSE(load_scene_rules(path, two_box_scene(), sources, diags));
  const std::string text = diags.render(sources);
  EXPECT_NE(text.find(":2:1: error: scene predicate 'contact' takes 2 arguments"),
            std::string::npos)
      << text;
}

TEST(LoadSceneRules, MixedTypesAreALocatedError) {
  const std::string path = write_temp("types.mln", "stable(object)\nhover(thing)\n");
  grammar::SourceManager sources;
  grammar::Diagnostics diags;
  EXPECT_FALSE(load_scene_rules(path, two_box_scene(), sources, diags));
  const std::string text = diags.render(sources);
  EXPECT_NE(text.find(":2:7: error: scene predicate 'hover' over type 'thing'"), std::string::npos)
      << text;
}

TEST(LoadSceneRules, RulesWithoutScenePredicatesAreRejected) {
  const std::string path = write_temp("none.mln", "smokes(person)\n");
  grammar::SourceManager sources;
  grammar::Diagnostics diags;
  EXPECT_FALSE(load_scene_rules(path, two_box_scene(), sources, diags));
  EXPECT_NE(diags.render(sources).find("declare none of the scene predicates"), std::string::npos);
}

TEST(LoadSceneRules, ASubsetOfThePredicates) {
  const std::string path =
      write_temp("subset.mln", "hover(o)\nhidden(o)\n2 hover(x) => hidden(x)\n");
  grammar::SourceManager sources;
  grammar::Diagnostics diags;
  auto sm = load_scene_rules(path, two_box_scene(), sources, diags);
  ASSERT_TRUE(sm) << diags.render(sources);
  EXPECT_EQ(declared_scene_predicates(*sm), std::vector<std::string>{"hover"});
  const engine::Database db = evidence_database(*sm, compute_evidence(two_box_scene(), {}));
  EXPECT_TRUE(db.atoms.empty());  // nothing hovers, yet hover is closed-world
  EXPECT_EQ(db.declared_closed.size(), 1u);
}

TEST(EvidenceDbText, AtomsAndClosedWorldMarkers) {
  const Scene scene = two_box_scene();
  const std::string text =
      evidence_db_text(scene, compute_evidence(scene, {}), {"table", "hover", "contact"});
  EXPECT_EQ(text,
            "// scene evidence (ksmc scene evidence); bodies: T = the table, 1, Top_box (id "
            "\"top-box\")\n"
            "object = {T, 1, Top_box}\n"
            "table(T)\n"
            "!hover(T)\n"
            "contact(T,1)\n"
            "contact(1,T)\n"
            "contact(1,Top_box)\n"
            "contact(Top_box,1)\n");
  EXPECT_THROW(evidence_db_text(scene, compute_evidence(scene, {}), {"supports"}),
               std::invalid_argument);
}

TEST(EvidenceDbText, ParsesBack) {
  const Scene scene = two_box_scene();
  std::vector<std::string> all;
  for (const auto& p : scene_predicate_registry()) all.push_back(p.name);
  const std::string text = evidence_db_text(scene, compute_evidence(scene, {}), all);
  grammar::SourceManager sources;
  grammar::Diagnostics diags;
  auto db = grammar::parse_db_text("e.db", text, sources, diags);
  ASSERT_TRUE(db) << diags.render(sources);
  EXPECT_FALSE(diags.has_errors()) << diags.render(sources);
  ASSERT_EQ(db->databases.size(), 1u);
  EXPECT_EQ(db->databases[0].domains.size(), 1u);
  EXPECT_EQ(db->databases[0].atoms.size(), 1u + 3u + 4u + 1u + 1u + 3u);
}

}  // namespace
}  // namespace ksmc::scene
