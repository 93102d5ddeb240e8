// build_model on .mln/.db text through the real parser: diagnostics with exact line:col,
// domains from evidence, expansion counts, and print -> re-parse -> same model.
#include <gtest/gtest.h>

#include "engine/model/builder.hpp"
#include "engine/model/model_text.hpp"
#include "engine/model/normal_form.hpp"
#include "grammar/parse.hpp"

namespace ksmc::engine {
namespace {

struct TextResult {
  std::optional<BuiltModel> built;
  std::string rendered;  ///< all diagnostics as the CLI prints them
};

TextResult build_text(const std::string& mln, const std::vector<std::string>& dbs = {},
                      grammar::WarningOptions warnings = {}) {
  grammar::SourceManager sources;
  grammar::Diagnostics diags(warnings);
  TextResult r;
  auto file = grammar::parse_mln_text("m.mln", mln, sources, diags);
  std::vector<grammar::ast::DbFile> evidence;
  for (std::size_t i = 0; i < dbs.size(); ++i) {
    auto db = grammar::parse_db_text("e" + std::to_string(i) + ".db", dbs[i], sources, diags);
    if (db) evidence.push_back(std::move(*db));
  }
  if (file && !diags.has_errors()) r.built = build_model(*file, evidence, diags);
  r.rendered = diags.render(sources);
  return r;
}

const grammar::WarningOptions kQuiet{true, {}, false};

TEST(BuilderText, TypeClashWithNoteRendered) {
  auto r = build_text("Teaches(prof, course)\nProf(prof)\n\n1 Teaches(p, c) => Prof(c)\n");
  EXPECT_FALSE(r.built);
  EXPECT_EQ(r.rendered,
            "m.mln:4:25: error: variable 'c' is used here as type 'prof' but as type 'course' "
            "before\n"
            "  1 Teaches(p, c) => Prof(c)\n"
            "                          ^\n"
            "m.mln:4:14: note: 'c' is used as type 'course' here\n"
            "  1 Teaches(p, c) => Prof(c)\n"
            "               ^\n");
}

TEST(BuilderText, EvidenceErrorsPointIntoTheDbFile) {
  auto r =
      build_text("Smokes(person)\n1 Smokes(x)\n", {"Smokes(Anna)\n!Smokes(Anna)\nDrinks(Bob)\n"});
  EXPECT_FALSE(r.built);
  EXPECT_EQ(r.rendered,
            "e0.db:2:1: error: atom Smokes(Anna) is given as false and as true\n"
            "  !Smokes(Anna)\n"
            "  ^\n"
            "e0.db:1:1: note: given as true here\n"
            "  Smokes(Anna)\n"
            "  ^\n"
            "e0.db:3:1: error: evidence for undeclared predicate 'Drinks'\n"
            "  Drinks(Bob)\n"
            "  ^\n");
}

TEST(BuilderText, DomainsGrowFromFormulasAndEvidenceOfSeveralFiles) {
  auto r = build_text(
      "person = {Anna}\nSmokes(person)\nFriends(person, person)\n"
      "1 Friends(x, Bob) => Smokes(x)\n",
      {"Friends(Chris, Dan)\n", "Smokes(Eve)\n---\nSmokes(Anna)\n"}, kQuiet);
  ASSERT_TRUE(r.built) << r.rendered;
  const Model& m = r.built->model;
  std::vector<std::string> names;
  for (ConstId c : m.type(*m.find_type("person")).domain) names.push_back(m.constants.name(c));
  EXPECT_EQ(names, (std::vector<std::string>{"Anna", "Bob", "Chris", "Dan", "Eve"}));
  EXPECT_EQ(r.built->databases.size(), 3u);
}

TEST(BuilderText, PlusAndStarExpansionCounts) {
  // univ-style: `+` over a type with 2 constants, `*` over 2 atoms (4 sign combinations).
  auto r = build_text(
      "phase = {Pre, Post}\nStudent(person)\nInPhase(person, phase)\n"
      "InPhase(s, +ph) => Student(s)\n"
      "*InPhase(s, Pre) v *InPhase(s, Post)\n",
      {}, kQuiet);
  ASSERT_TRUE(r.built) << r.rendered;
  const auto& f = r.built->model.formulas;
  ASSERT_EQ(f.size(), 6u);
  EXPECT_EQ(f[0].expansion, "+ph=Pre");
  EXPECT_EQ(print_formula(r.built->model, f[1]), "(InPhase(s,Post) => Student(s))");
  EXPECT_EQ(f[5].expansion, "*signs=--");
  EXPECT_EQ(print_formula(r.built->model, f[5]), "(!InPhase(s,Pre) v !InPhase(s,Post))");
  for (const auto& wf : f) EXPECT_FALSE(wf.has_weight);
}

TEST(BuilderText, PrintedModelReadsBackToTheSameModel) {
  const std::string source =
      "t = {1,...,3}\nOutcome(t, f!)\nFair(t)\n"
      "log(0.9/0.1) Outcome(x, +y)\n"
      "Fair(x) v EXIST y (Outcome(x, y) ^ !(y = F1)).\n"
      "-0.5 Fair(x) <=> (Outcome(x, F1) ^ Fair(\"odd name\"))\n"
      "@2 Fair(x) => Outcome(x, F1)\n";
  auto first = build_text(source, {}, kQuiet);
  ASSERT_TRUE(first.built) << first.rendered;
  const std::string printed = print_model(first.built->model);
  auto second = build_text(printed, {}, kQuiet);
  ASSERT_TRUE(second.built) << second.rendered << "\n" << printed;
  EXPECT_EQ(print_model(second.built->model), printed);
  const auto& a = first.built->model.formulas;
  const auto& b = second.built->model.formulas;
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    // Constant ids may differ (the printed domains list constants in another order): compare
    // by names.
    EXPECT_EQ(print_formula(first.built->model, a[i]), print_formula(second.built->model, b[i]));
    EXPECT_EQ(a[i].variables.size(), b[i].variables.size());
    EXPECT_EQ(a[i].hard, b[i].hard);
    EXPECT_NEAR(a[i].weight, b[i].weight, 1e-12);
    EXPECT_EQ(a[i].fixed, b[i].fixed);
  }
}

TEST(BuilderText, QueryItemsResolveWithLocatedErrors) {
  grammar::SourceManager sources;
  grammar::Diagnostics diags(kQuiet);
  auto mln = grammar::parse_mln_text("m.mln",
                                     "Friends(person, person)\nSmokes(person)\n"
                                     "1 Friends(x, y) => Smokes(x)\n",
                                     sources, diags);
  auto db = grammar::parse_db_text("e.db", "Friends(Anna, Bob)\n", sources, diags);
  ASSERT_TRUE(mln && db);
  auto built = build_model(*mln, {*db}, diags);
  ASSERT_TRUE(built) << diags.render(sources);
  auto good = grammar::parse_query_text("-q", "Smokes,Friends(Anna,x)", sources, diags);
  ASSERT_TRUE(good);
  auto q = resolve_query(built->model, *good, diags);
  ASSERT_TRUE(q) << diags.render(sources);
  ASSERT_EQ(q->size(), 2u);
  EXPECT_TRUE((*q)[0].args.empty());
  EXPECT_EQ(built->model.constants.name((*q)[1].args.at(0).value()), "Anna");
  EXPECT_FALSE((*q)[1].args.at(1).has_value());
  auto bad = grammar::parse_query_text("-q", "Cancer,Smokes(Zed),Friends(Anna)", sources, diags);
  ASSERT_TRUE(bad);
  EXPECT_FALSE(resolve_query(built->model, *bad, diags));
  EXPECT_EQ(diags.render(sources),
            "-q:1:1: error: unknown predicate 'Cancer' in query\n"
            "  Cancer,Smokes(Zed),Friends(Anna)\n"
            "  ^\n"
            "-q:1:15: error: unknown constant 'Zed' of type 'person' in query\n"
            "  Cancer,Smokes(Zed),Friends(Anna)\n"
            "                ^\n"
            "-q:1:20: error: predicate 'Friends' takes 2 arguments but the query gives 1\n"
            "  Cancer,Smokes(Zed),Friends(Anna)\n"
            "                     ^\n"
            "m.mln:1:1: note: 'Friends' is declared here\n"
            "  Friends(person, person)\n"
            "  ^\n");
}

TEST(BuilderText, WeightSplitOfAlchemySmokingIsTwoClausesOfHalfTheWeight) {
  // /work/shared/corpus/alchemy/REFERENCE.md: 0.8 Smokes(x) <=> Cancer(x) is run by Alchemy as
  // two clauses of weight 0.4.
  auto r = build_text("Smokes(person)\nCancer(person)\n0.8 Smokes(x) <=> Cancer(x)\n");
  ASSERT_TRUE(r.built) << r.rendered;
  Model split = split_weights_over_clauses(r.built->model);
  ASSERT_EQ(split.formulas.size(), 2u);
  EXPECT_DOUBLE_EQ(split.formulas[0].weight, 0.4);
  EXPECT_DOUBLE_EQ(split.formulas[1].weight, 0.4);
  // In Alchemy's order: a <=> b is (a v !b) ^ (!a v b).
  EXPECT_EQ(print_formula(split, split.formulas[0]), "(Smokes(x) v !Cancer(x))");
  EXPECT_EQ(print_formula(split, split.formulas[1]), "(!Smokes(x) v Cancer(x))");
}

}  // namespace
}  // namespace ksmc::engine
