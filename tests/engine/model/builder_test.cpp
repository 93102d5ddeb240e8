// build_model on ASTs built in C++: every diagnostic (text and line:col), types, domains.
#include "engine/model/builder.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/model/normal_form.hpp"
#include "tests/engine/model/build_helpers.hpp"

namespace ksmc::engine {
namespace {

using namespace ksmc::test;
using K = grammar::ast::Formula::Kind;

using Result = BuildResult;

Result build(const MlnBuilder& m, std::vector<grammar::ast::DbFile> evidence = {},
             BuildOptions options = {}, grammar::WarningOptions warnings = {}) {
  return build_with(m, evidence, options, warnings);
}

/// The smokers model: person, Smokes/Cancer/Friends.
MlnBuilder smokers() {
  MlnBuilder m;
  m.pred("Smokes", {"person"}, at(1, 1))
      .pred("Cancer", {"person"}, at(2, 1))
      .pred("Friends", {"person", "person"}, at(3, 1));
  m.soft(1.5,
         implies(atom("Smokes", {var("x", at(5, 12))}, at(5, 5)),
                 atom("Cancer", {var("x", at(5, 27))}, at(5, 20))),
         at(5, 1));
  m.soft(1.1,
         implies(atom("Friends", {var("x", at(6, 13)), var("y", at(6, 15))}, at(6, 5)),
                 iff(atom("Smokes", {var("x", at(6, 29))}, at(6, 22)),
                     atom("Smokes", {var("y", at(6, 43))}, at(6, 36)))),
         at(6, 1));
  return m;
}

TEST(Builder, SmokersBuildsCleanWithDomainsFromEvidence) {
  auto r = build(smokers(), {db({ev("Friends", {cst("Anna"), cst("Bob")}),
                                 ev("Smokes", {cst("Anna")}), ev("Cancer", {cst("Chris")}, '-')})});
  ASSERT_TRUE(r.built) << ::testing::PrintToString(r.diags);
  EXPECT_TRUE(r.diags.empty()) << ::testing::PrintToString(r.diags);
  const Model& m = r.built->model;
  ASSERT_EQ(m.types.size(), 1u);
  EXPECT_EQ(m.types[0].name, "person");
  EXPECT_EQ(m.types[0].domain.size(), 3u);
  ASSERT_EQ(m.formulas.size(), 2u);
  EXPECT_DOUBLE_EQ(m.formulas[0].weight, 1.5);
  EXPECT_EQ(m.formulas[1].variables.size(), 2u);
  EXPECT_EQ(m.formulas[1].text, "(Friends(x,y) => (Smokes(x) <=> Smokes(y)))");
  ASSERT_EQ(r.built->databases.size(), 1u);
  EXPECT_EQ(r.built->databases[0].atoms.size(), 3u);
  // Cancer occurs only with a false atom: declared closed.
  ASSERT_EQ(r.built->databases[0].declared_closed.size(), 1u);
  EXPECT_EQ(m.predicate(r.built->databases[0].declared_closed[0]).name, "Cancer");
}

TEST(Builder, UndeclaredPredicateWithDidYouMean) {
  MlnBuilder m = smokers();
  m.soft(1, atom("smokes", {var("x", at(7, 10))}, at(7, 3)), at(7, 1));
  m.soft(1, atom("Drinks", {var("x", at(8, 10))}, at(8, 3)), at(8, 1));
  auto r = build(m);
  EXPECT_FALSE(r.built);
  EXPECT_EQ(r.diags, (std::vector<std::string>{
                         "7:3: error: undeclared predicate 'smokes'; did you mean 'Smokes'?",
                         "  1:1: note: 'Smokes' is declared here",
                         "8:3: error: undeclared predicate 'Drinks'"}));
}

TEST(Builder, ArityMismatchHasNoteAtDeclaration) {
  MlnBuilder m = smokers();
  m.soft(1, atom("Smokes", {var("x", at(7, 10)), var("y", at(7, 12))}, at(7, 3)), at(7, 1));
  auto r = build(m);
  EXPECT_FALSE(r.built);
  EXPECT_EQ(r.diags, (std::vector<std::string>{
                         "7:3: error: predicate 'Smokes' takes 1 argument but is given 2",
                         "  1:1: note: 'Smokes(person)' is declared here"}));
}

TEST(Builder, VariableAtTwoTypesIsAnErrorWithNote) {
  MlnBuilder m;
  m.pred("Teaches", {"prof", "course"}, at(1, 1)).pred("Prof", {"prof"}, at(2, 1));
  m.soft(1,
         implies(atom("Teaches", {var("p", at(3, 11)), var("c", at(3, 14))}, at(3, 3)),
                 atom("Prof", {var("c", at(3, 26))}, at(3, 21))),
         at(3, 1));
  auto r = build(m);
  EXPECT_FALSE(r.built);
  EXPECT_EQ(r.diags, (std::vector<std::string>{
                         "3:26: error: variable 'c' is used here as type 'prof' but as type "
                         "'course' before",
                         "  3:14: note: 'c' is used as type 'course' here"}));
}

TEST(Builder, EqualityTypesFlowAndClash) {
  MlnBuilder m;
  m.pred("P", {"a"}, at(1, 1)).pred("Q", {"b"}, at(2, 1));
  // P(x) ^ P(y) ^ x != y: fine (y gets a by position, both compared).
  m.soft(
      1,
      conj({atom("P", {var("x", at(3, 5))}, at(3, 3)), atom("P", {var("y", at(3, 12))}, at(3, 10)),
            equal(var("x", at(3, 17)), var("y", at(3, 22)), at(3, 17), true)}),
      at(3, 1));
  // P(x) ^ Q(y) ^ x = y: the two sides have different types.
  m.soft(
      1,
      conj({atom("P", {var("x", at(4, 5))}, at(4, 3)), atom("Q", {var("y", at(4, 12))}, at(4, 10)),
            equal(var("x", at(4, 17)), var("y", at(4, 21)), at(4, 17))}),
      at(4, 1));
  auto r = build(m, {}, {}, grammar::WarningOptions{true, {}, false});
  EXPECT_FALSE(r.built);
  EXPECT_EQ(r.diags,
            (std::vector<std::string>{
                "4:17: error: the two sides of '=' have different types: 'x' is 'a', 'y' "
                "is 'b'",
                "  4:5: note: 'x' gets type 'a' here", "  4:12: note: 'y' gets type 'b' here"}));
}

TEST(Builder, UntypedSideOfEqualityTakesTheOtherType) {
  MlnBuilder m;
  m.pred("P", {"a"}, at(1, 1));
  // EXIST y (P(x) ^ y = x ^ !(y = A)): y only occurs in equalities, typed 'a' through x; the
  // constant A joins the domain of a.
  m.soft(1,
         exists({var("y", at(2, 9))},
                conj({atom("P", {var("x", at(2, 14))}, at(2, 12)),
                      equal(var("y", at(2, 19)), var("x", at(2, 23)), at(2, 19)),
                      equal(var("y", at(2, 30)), cst("A", at(2, 34)), at(2, 30), true)}),
                at(2, 3)),
         at(2, 1));
  auto r = build(m);
  ASSERT_TRUE(r.built) << ::testing::PrintToString(r.diags);
  const auto& wf = r.built->model.formulas[0];
  EXPECT_EQ(wf.variables.size(), 2u);
  EXPECT_EQ(wf.variables[0].name, "y");
  EXPECT_EQ(index(wf.variables[0].type), 0u);
  EXPECT_EQ(r.built->model.types[0].domain.size(), 1u);
  EXPECT_EQ(print_formula(r.built->model, wf), "EXIST y (P(x) ^ (y = x) ^ !(y = A))");
}

TEST(Builder, VariableOnlyInEqualitiesCannotBeTyped) {
  MlnBuilder m;
  m.pred("P", {"a"}, at(1, 1));
  m.soft(1,
         conj({atom("P", {cst("A")}, at(2, 3)), equal(var("u", at(2, 10)), var("v", at(2, 14)))}),
         at(2, 1));
  auto r = build(m, {}, {}, grammar::WarningOptions{true, {}, false});
  EXPECT_FALSE(r.built);
  EXPECT_EQ(r.diags, (std::vector<std::string>{
                         "2:10: error: cannot infer the type of variable 'u' (it is not an "
                         "argument of any predicate)",
                         "2:14: error: cannot infer the type of variable 'v' (it is not an "
                         "argument of any predicate)"}));
}

TEST(Builder, DuplicateAndConflictingDeclarations) {
  MlnBuilder m = smokers();
  m.pred("Smokes", {"person"}, at(7, 1)).pred("Cancer", {"person", "person"}, at(8, 1));
  auto r = build(m);
  EXPECT_FALSE(r.built);
  EXPECT_EQ(r.diags, (std::vector<std::string>{
                         "7:1: warning: predicate 'Smokes' is declared twice",
                         "  1:1: note: first declared here",
                         "8:1: error: conflicting declaration 'Cancer(person, person)' of "
                         "predicate 'Cancer'",
                         "  2:1: note: previously declared as 'Cancer(person)'"}));
}

TEST(Builder, MutexMarkersAndClosedWorldDeclaration) {
  MlnBuilder m;
  m.pred("Outcome", {"throw", "face!"}, at(1, 1)).pred("Tag", {"item", "label?"}, at(2, 1));
  m.file.statements[0].predicate.closed_world = true;
  m.soft(1, atom("Outcome", {var("t"), cst("F1")}, at(3, 1)), at(3, 1));
  m.soft(1, atom("Tag", {var("i"), cst("L")}, at(4, 1)), at(4, 1));
  auto r = build(m, {}, {}, grammar::WarningOptions{true, {}, false});
  ASSERT_TRUE(r.built) << ::testing::PrintToString(r.diags);
  const auto& p = r.built->model.predicates;
  EXPECT_EQ(p[0].arg_constraints,
            (std::vector<ArgConstraint>{ArgConstraint::None, ArgConstraint::ExactlyOne}));
  EXPECT_TRUE(p[0].closed_world_decl);
  EXPECT_TRUE(p[0].has_mutex());
  EXPECT_EQ(p[1].arg_constraints[1], ArgConstraint::AtMostOne);
  EXPECT_FALSE(p[1].closed_world_decl);
}

TEST(Builder, FunctionTermIsAVariableWithTheFunctionAsAntecedent) {
  MlnBuilder m = smokers();
  m.function("person", "motherOf", {"person"}, at(4, 1));
  grammar::ast::Term f;
  f.kind = grammar::ast::Term::Kind::Function;
  f.name = "motherOf";
  f.args = {var("x")};
  f.loc = at(7, 10);
  m.soft(1, atom("Smokes", {f}, at(7, 3)), at(7, 1));
  auto r = build(m);
  ASSERT_TRUE(r.built);
  EXPECT_TRUE(r.diags.empty());
  const Model& model = r.built->model;
  ASSERT_FALSE(model.formulas.empty());
  EXPECT_EQ(print_formula(model, model.formulas.back()),
            "(motherOf(fv1_motherOf,x) => Smokes(fv1_motherOf))");
  EXPECT_TRUE(model.predicate(*model.find_predicate("motherOf")).function);
}

TEST(Builder, PracmlnVariablesNeedThePracmlnDialect) {
  MlnBuilder m = smokers();
  grammar::ast::Term q = var("y", at(7, 10));
  q.exist_unique = true;
  m.soft(1, atom("Friends", {var("x", at(7, 11)), q}, at(7, 3)), at(7, 1));
  auto r = build(m, {}, {}, grammar::WarningOptions{true, {}, false});
  EXPECT_FALSE(r.built);
  EXPECT_EQ(r.diags, (std::vector<std::string>{
                         "7:10: error: pracmln variable '?y' (PRAC grammar): read with --dialect "
                         "pracmln"}));
}

TEST(Builder, SingleVariableAndUnusedPredicateWarnings) {
  MlnBuilder m = smokers();
  m.pred("Drinks", {"person"}, at(4, 1));
  m.soft(1,
         implies(atom("Smokes", {var("x", at(7, 10))}, at(7, 3)),
                 atom("Cancer", {var("y", at(7, 23))}, at(7, 16))),
         at(7, 1));
  auto r = build(m);
  ASSERT_TRUE(r.built);
  EXPECT_EQ(r.diags, (std::vector<std::string>{
                         "4:1: warning: predicate 'Drinks' is declared but never used",
                         "7:10: warning: variable 'x' occurs only once in this formula",
                         "7:23: warning: variable 'y' occurs only once in this formula"}));
  // A unit formula mentions its variable once without a warning.
  MlnBuilder unit = smokers();
  unit.soft(-1, atom("Smokes", {var("x", at(7, 10))}, at(7, 3)), at(7, 1));
  EXPECT_TRUE(build(unit).diags.empty()) << ::testing::PrintToString(build(unit).diags);
  // Switched off by name, and all at once.
  EXPECT_TRUE(build(m, {}, {},
                    grammar::WarningOptions{false, {"single-variable", "unused-predicate"}, false})
                  .diags.empty());
  // --Werror: the warnings fail the build.
  auto strict = build(m, {}, {}, grammar::WarningOptions{false, {}, true});
  EXPECT_FALSE(strict.built);
  EXPECT_EQ(strict.diags.size(), 3u);
}

TEST(Builder, ConstantUsedAtTwoTypesIsAWarning) {
  // ConstantTable allows a constant in several domains (numbers often are); a name used at two
  // types is still worth a warning, once per constant.
  MlnBuilder m;
  m.pred("Owns", {"person", "thing"}, at(1, 1)).pred("Likes", {"person", "person"}, at(2, 1));
  m.soft(1, atom("Owns", {cst("Bob", at(3, 8)), cst("Car", at(3, 12))}, at(3, 3)), at(3, 1));
  m.soft(1, atom("Likes", {cst("Car", at(4, 9)), cst("Bob", at(4, 14))}, at(4, 3)), at(4, 1));
  m.soft(1, atom("Likes", {cst("Car", at(5, 9)), cst("Bob", at(5, 14))}, at(5, 3)), at(5, 1));
  auto r = build(m);
  ASSERT_TRUE(r.built);
  EXPECT_EQ(r.diags, (std::vector<std::string>{
                         "4:9: warning: constant 'Car' is used as type 'person' here and as type "
                         "'thing' before",
                         "  3:12: note: used as 'thing' here"}));
  EXPECT_EQ(r.built->model.types[0].domain.size(), 2u);  // person: Bob, Car
  EXPECT_EQ(r.built->model.types[1].domain.size(), 1u);  // thing: Car
}

}  // namespace
}  // namespace ksmc::engine
