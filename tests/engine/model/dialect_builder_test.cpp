// build_model on the dialect constructs with a meaning in the model (docs/dialects.md): LoMRF
// `t++`/`t--` and Alchemy `succ` (built-in successor functions over integer domains), ProbCog
// `domSize(t)` weights and `P(F) = p` constraints, pracmln `float('inf')`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "engine/model/builder.hpp"
#include "grammar/parse.hpp"

namespace ksmc::engine {
namespace {

struct Built {
  std::optional<BuiltModel> built;
  std::string rendered;
};

Built build(const std::string& mln, grammar::Dialect dialect, const std::string& db = "",
            bool with_db = false) {
  grammar::SourceManager sources;
  grammar::Diagnostics diags(grammar::WarningOptions{true, {}, false});
  grammar::ParseOptions popts;
  popts.dialect = dialect;
  auto file = grammar::parse_mln_text("m.mln", mln, sources, diags, popts);
  std::vector<grammar::ast::DbFile> evidence;
  if (with_db) {
    auto d = grammar::parse_db_text("e.db", db, sources, diags);
    if (d) evidence.push_back(std::move(*d));
  }
  Built r;
  BuildOptions bopts;
  bopts.dialect = dialect;
  if (file && !diags.has_errors()) r.built = build_model(*file, evidence, diags, bopts);
  r.rendered = diags.render(sources);
  return r;
}

/// The (value, argument) pairs of the true atoms of predicate `name` in database 0, by name.
std::set<std::pair<std::string, std::string>> pairs(const BuiltModel& b, const std::string& name) {
  std::set<std::pair<std::string, std::string>> out;
  auto p = b.model.find_predicate(name);
  if (!p || b.databases.empty()) return out;
  for (const EvidenceAtom& a : b.databases[0].atoms) {
    if (a.pred != *p || a.truth != EvidenceAtom::Truth::True) continue;
    out.emplace(b.model.constants.name(a.args[0]), b.model.constants.name(a.args[1]));
  }
  return out;
}

TEST(Successor, LomrfPlusPlusIsAFunctionOverTheIntegerDomain) {
  auto r = build("time = {0,...,3}\nH(time)\nH(t) => H(t++).\nH(t--) => H(t).\n",
                 grammar::Dialect::Lomrf);
  ASSERT_TRUE(r.built) << r.rendered;
  // The last point has no successor, the first no predecessor.
  using P = std::set<std::pair<std::string, std::string>>;
  EXPECT_EQ(pairs(*r.built, "succ__time"), (P{{"1", "0"}, {"2", "1"}, {"3", "2"}}));
  EXPECT_EQ(pairs(*r.built, "pred__time"), (P{{"0", "1"}, {"1", "2"}, {"2", "3"}}));
  // H(t) => H(t++) is `succ__time(v, t) => (H(t) => H(v))`.
  const WeightedFormula& f = r.built->model.formulas[0];
  ASSERT_EQ(f.formula.op, Formula::Op::Implies);
  EXPECT_EQ(r.built->model.predicate(f.formula.children[0].pred).name, "succ__time");
  EXPECT_TRUE(f.hard);
}

TEST(Successor, AlchemySuccUsesTheEvidenceDomainAndSkipsNonIntegers) {
  auto r = build("N(num)\n1 N(x) => N(succ(x))\n", grammar::Dialect::Alchemy,
                 "N(1)\nN(2)\nN(4)\nN(Big)\n", true);
  ASSERT_TRUE(r.built) << r.rendered;
  using P = std::set<std::pair<std::string, std::string>>;
  EXPECT_EQ(pairs(*r.built, "succ__num"), (P{{"2", "1"}}));
}

TEST(Successor, SuccTakesOneArgument) {
  auto r = build("N(num)\n1 N(x) => N(succ(x, x))\n", grammar::Dialect::Alchemy);
  EXPECT_FALSE(r.built);
  EXPECT_NE(r.rendered.find("'succ' takes 1 argument but is given 2"), std::string::npos)
      << r.rendered;
}

TEST(DomSize, WeightsUseTheFinalDomains) {
  // ProbCog's student_course2.a.mln, first formula: with one course, domSize = 1 and
  // logx(1) = 0 (ProbCog's grounding reference: 1.5604290525533999).
  auto r = build(
      "takes(student, course)\n"
      "1.54707223854+(0.0133568140134*domSize(course))+(-0.542980049287*logx(domSize(course))) "
      "takes(x, y)\n"
      "domSize(student) / 2 takes(x, y) ^ takes(x, y2)\n",
      grammar::Dialect::Pracmln, "student = {S1, S2, S3}\ncourse = {C}\n", true);
  ASSERT_TRUE(r.built) << r.rendered;
  EXPECT_NEAR(r.built->model.formulas[0].weight, 1.5604290525533999, 1e-12);
  EXPECT_DOUBLE_EQ(r.built->model.formulas[1].weight, 1.5);
  auto bad = build("p(t)\ndomSize(u) p(x)\n", grammar::Dialect::Pracmln);
  EXPECT_NE(bad.rendered.find("unknown type 'u' in 'domSize(u)'"), std::string::npos)
      << bad.rendered;
}

TEST(PythonInfinity, FloatInfIsHard) {
  auto r = build("p(t)\nt = {A, B}\n-float('inf') p(x) ^ p(y)\nfloat('inf') p(x)\n",
                 grammar::Dialect::Pracmln);
  ASSERT_TRUE(r.built) << r.rendered;
  EXPECT_TRUE(r.built->model.formulas[0].hard);
  EXPECT_EQ(r.built->model.formulas[0].formula.op, Formula::Op::Not);
  EXPECT_TRUE(r.built->model.formulas[1].hard);
}

TEST(ProbabilityConstraint, NamesItsFormula) {
  auto r = build(
      "attr(object)\nobject = {A, B}\n0 attr(x)\n4 attr(x) ^ attr(y) ^ !(x = y)\n"
      "P(attr(x)) = 0.4\n",
      grammar::Dialect::Pracmln);
  ASSERT_TRUE(r.built) << r.rendered;
  ASSERT_EQ(r.built->model.formulas.size(), 2u);  // the constraint is no formula
  ASSERT_EQ(r.built->model.probability_constraints.size(), 1u);
  EXPECT_EQ(r.built->model.probability_constraints[0].formula, 0u);
  EXPECT_DOUBLE_EQ(r.built->model.probability_constraints[0].probability, 0.4);
  auto missing = build("attr(object)\n0 attr(x)\nP(attr(A)) = 0.4\n", grammar::Dialect::Pracmln);
  EXPECT_FALSE(missing.built);
  EXPECT_NE(missing.rendered.find("m.mln:3:1: error: the formula of this probability constraint "
                                  "is not a formula of the model"),
            std::string::npos)
      << missing.rendered;
  auto complex = build("attr(object)\n0 attr(x) v attr(A)\nP(attr(x) v attr(A)) = 0.4\n",
                       grammar::Dialect::Pracmln);
  EXPECT_NE(complex.rendered.find("other than an atom or a negated atom is not supported yet"),
            std::string::npos)
      << complex.rendered;
}

TEST(Fuzzy, ConjunctionsExpandOverTheDegrees) {
  const std::string mln =
      "#fuzzy\nis_a(sense, concept)\nhas(word, sense)\nrole(word)\n"
      "2 role(w) ^ has(w, s) ^ is_a(s, Coffee)\n";
  auto r = build(mln, grammar::Dialect::Pracmln,
                 "0.2 is_a(S1, Coffee)\n0.7 is_a(S2, Coffee)\n0 is_a(S3, Coffee)\n"
                 "is_a(S4, Tea)\nhas(W, S1)\n",
                 true);
  ASSERT_TRUE(r.built) << r.rendered;
  const Model& m = r.built->model;
  // One copy per binding of s with a degree above 0, weight 2 * degree; is_a removed.
  ASSERT_EQ(m.formulas.size(), 2u);
  EXPECT_DOUBLE_EQ(m.formulas[0].weight, 2 * 0.2);
  EXPECT_DOUBLE_EQ(m.formulas[1].weight, 2 * 0.7);
  EXPECT_EQ(m.formulas[0].formula.children.size(), 2u);  // role(w) ^ has(w, S1)
  EXPECT_EQ(m.constants.name(make_id<ConstId>(m.formulas[0].formula.children[1].terms[1].id)),
            "S1");
  // The degrees are no evidence atoms of the network.
  for (const EvidenceAtom& a : r.built->databases[0].atoms) {
    EXPECT_NE(m.predicate(a.pred).name, "is_a");
  }
  auto negated = build("#fuzzy\nis_a(sense, concept)\nrole(sense)\n1 role(s) ^ !is_a(s, Coffee)\n",
                       grammar::Dialect::Pracmln, "0.2 is_a(S1, Coffee)\n", true);
  EXPECT_NE(negated.rendered.find("other than a positive literal of a conjunction is not "
                                  "supported yet"),
            std::string::npos)
      << negated.rendered;
}

}  // namespace
}  // namespace ksmc::engine
