// build_model on RockIt's numeric extension (docs/dialects.md, RockIt): numeric predicates
// `p(x, y) := [expr]` and arithmetic terms `q([x + 1])`, materialised as closed-world evidence.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "engine/model/builder.hpp"
#include "grammar/parse.hpp"

namespace ksmc::engine {
namespace {

struct Built {
  std::optional<BuiltModel> built;
  std::string rendered;
};

Built build(const std::string& mln, const std::string& db) {
  grammar::SourceManager sources;
  grammar::Diagnostics diags(grammar::WarningOptions{true, {}, false});
  grammar::ParseOptions popts;
  popts.dialect = grammar::Dialect::Rockit;
  auto file = grammar::parse_mln_text("m.mln", mln, sources, diags, popts);
  std::vector<grammar::ast::DbFile> evidence;
  auto d = grammar::parse_db_text("e.db", db, sources, diags);
  if (d) evidence.push_back(std::move(*d));
  Built r;
  BuildOptions bopts;
  bopts.dialect = grammar::Dialect::Rockit;
  if (file && !diags.has_errors()) r.built = build_model(*file, evidence, diags, bopts);
  r.rendered = diags.render(sources);
  return r;
}

/// The true atoms of `name` in database 0, as "A,B,C".
std::set<std::string> atoms(const BuiltModel& b, const std::string& name) {
  std::set<std::string> out;
  auto p = b.model.find_predicate(name);
  if (!p || b.databases.empty()) return out;
  for (const EvidenceAtom& a : b.databases[0].atoms) {
    if (a.pred != *p || a.truth != EvidenceAtom::Truth::True) continue;
    std::string s;
    for (ConstId c : a.args) s += (s.empty() ? "" : ",") + b.model.constants.name(c);
    out.insert(s);
  }
  return out;
}

std::set<std::string> domain(const BuiltModel& b, const std::string& type) {
  std::set<std::string> out;
  auto t = b.model.find_type(type);
  if (!t) return out;
  for (ConstId c : b.model.type(*t).domain) out.insert(b.model.constants.name(c));
  return out;
}

using S = std::set<std::string>;

TEST(NumericPredicate, TrueWhereTheExpressionHolds) {
  auto r = build("*p(int_, int_, float_)\nlt(x, y) := [x < y]\nconf: !p(x, y, conf) v lt(x, y)\n",
                 "p(\"0\", \"1\", 1.0)\np(\"1\", \"0\", 1.0)\n");
  ASSERT_TRUE(r.built) << r.rendered;
  EXPECT_EQ(atoms(*r.built, "lt"), (S{"0,1"}));
  // Closed world, over int_.
  const PredicateInfo& lt = r.built->model.predicate(*r.built->model.find_predicate("lt"));
  EXPECT_TRUE(lt.closed_world_decl);
  EXPECT_EQ(r.built->model.type(lt.arg_types[0]).name, "int_");
}

TEST(NumericPredicate, ArgumentOrderIsTheDeclaration) {
  auto r = build(
      "*p(int_, int_, int_, float_)\nsum(x, y, z) := [z == x + y]\n"
      "conf: !p(x, y, z, conf) v sum(x, y, z)\n",
      "p(\"1\", \"1\", \"2\", 1.0)\n");
  ASSERT_TRUE(r.built) << r.rendered;
  EXPECT_EQ(atoms(*r.built, "sum"), (S{"1,1,2"}));
}

std::string read(const std::string& rel) {
  std::ifstream in(std::string(KSMC_SOURCE_DIR) + "/tests/data/corpus/rockit/" + rel);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(NumericPredicate, RockItsDocumentedExample) {
  // numeric_examples/prog_np: RockIt's documentation gives the MAP state sum("1.0","1.0","2.0")
  // for the evidence sumP(1,1,2) and sumP(1,1,1): only the tuple where x + y == z.
  auto r = build(read("numeric_examples/prog_np.mln"), read("numeric_examples/evidence_np.db"));
  ASSERT_TRUE(r.built) << r.rendered;
  EXPECT_EQ(atoms(*r.built, "sum"), (S{"1,1,2"}));
}

TEST(NumericPredicate, TheCorpusIntervalRelations) {
  // numeric_generic/prog_interval (the unbracketed form with '&'): Allen's relations.
  auto r =
      build(read("numeric_generic/prog_interval.mln"), read("numeric_generic/data_interval.db"));
  ASSERT_TRUE(r.built) << r.rendered;
  auto has = [&](const std::string& p, const std::string& args) {
    return atoms(*r.built, p).count(args) == 1;
  };
  EXPECT_TRUE(has("before", "10,20,30,40"));
  EXPECT_FALSE(has("before", "10,36,30,40"));
  EXPECT_TRUE(has("meets", "10,30,30,40"));
  EXPECT_FALSE(has("meets", "10,32,30,40"));
  EXPECT_TRUE(has("overlaps", "10,32,30,40"));
  EXPECT_FALSE(has("overlaps", "10,29,30,40"));
  EXPECT_TRUE(has("during", "15,29,10,40"));
  EXPECT_FALSE(has("during", "15,29,15,40"));
  EXPECT_TRUE(has("equal", "10,10,10,10"));
  EXPECT_FALSE(has("equal", "10,9,10,9"));
}

TEST(NumericPredicate, DivisionByZeroIsFalse) {
  auto r = build(
      "*p(int_, int_, int_, float_)\ndiv(x, y, z) := [x / y == z]\n"
      "conf: !p(x, y, z, conf) v div(x, y, z)\n",
      "p(\"0\", \"0\", \"0\", 1.0)\np(\"4\", \"2\", \"2\", 1.0)\n");
  ASSERT_TRUE(r.built) << r.rendered;
  EXPECT_TRUE(atoms(*r.built, "div").count("4,2,2"));
  EXPECT_FALSE(atoms(*r.built, "div").count("0,0,0"));
}

TEST(NumericPredicate, EvidenceForItIsAnError) {
  auto r = build("*p(int_, float_)\nbig(x) := [x > 10]\nconf: !p(x, conf) v big(x)\n",
                 "p(\"11\", 1.0)\nbig(\"3\")\n");
  EXPECT_FALSE(r.built);
  EXPECT_NE(r.rendered.find("e.db:2:1: error: 'big' is a numeric predicate"), std::string::npos)
      << r.rendered;
}

TEST(NumericPredicate, ConstantsMustBeNumbers) {
  auto r = build("*p(int_, float_)\nbig(x) := [x > 10]\nconf: !p(x, conf) v big(x)\n",
                 "p(\"eleven\", 1.0)\n");
  EXPECT_FALSE(r.built);
  EXPECT_NE(r.rendered.find("the constant 'eleven' of type 'int_' is not a number"),
            std::string::npos)
      << r.rendered;
}

TEST(ArithmeticTerm, ValuesJoinTheDomainAsRockItNamesThem) {
  // RockIt's documentation example (doc/documentation.tex): all sums of the values.
  auto r = build("*val(int_)\nsum(int_, int_, int_)\n!val(x) v !val(y) v sum(x, y, [x+y]).\n",
                 "val(\"1\")\nval(\"2\")\n");
  ASSERT_TRUE(r.built) << r.rendered;
  EXPECT_EQ(domain(*r.built, "int_"), (S{"1", "2", "2.0", "3.0", "4.0"}));
  // Only the bindings the closed-world evidence does not satisfy get a value.
  EXPECT_EQ(atoms(*r.built, "arith__1"), (S{"2.0,1,1", "3.0,1,2", "3.0,2,1", "4.0,2,2"}));
}

TEST(ArithmeticTerm, ValuesFeedOtherClausesUntilNothingNewAppears) {
  auto r = build("*val(int_)\nsum(int_)\ntest(int_)\n!val(x) v sum([x+1]).\n!sum(x) v test(x).\n",
                 "val(\"5\")\nval(\"6\")\n");
  ASSERT_TRUE(r.built) << r.rendered;
  EXPECT_EQ(domain(*r.built, "int_"), (S{"5", "6", "6.0", "7.0"}));
  EXPECT_EQ(atoms(*r.built, "arith__1"), (S{"6.0,5", "7.0,6"}));
}

TEST(ArithmeticTerm, WithoutVariablesIsAConstant) {
  auto r = build("*val(int_)\nq(int_)\n!val(x) v q([2*3]).\n", "val(\"1\")\n");
  ASSERT_TRUE(r.built) << r.rendered;
  EXPECT_TRUE(domain(*r.built, "int_").count("6.0"));
  EXPECT_FALSE(r.built->model.find_predicate("arith__1"));
}

TEST(ArithmeticTerm, ADomainWithoutEndIsRefused) {
  // Nothing closed-world limits t: every new time point asks for the next one.
  auto r = build("p(t)\nnext(t)\n!p(t) v next([t+1]).\n!next(t) v p(t).\n", "p(\"0\")\n");
  EXPECT_FALSE(r.built);
  EXPECT_NE(r.rendered.find("keep adding constants to the domain of 't'"), std::string::npos)
      << r.rendered;
  EXPECT_NE(r.rendered.find("not supported yet"), std::string::npos);
}

TEST(ArithmeticTerm, ErrorsAreLocated) {
  auto r = build("*val(int_)\nq(int_)\n!val(x) v q([x + foo(x)]).\n", "val(\"1\")\n");
  EXPECT_FALSE(r.built);
  EXPECT_NE(r.rendered.find("m.mln:3:18: error: unknown function 'foo'"), std::string::npos)
      << r.rendered;
  auto untyped = build("*val(int_)\nq(int_)\n!val(x) v q([y + 1]).\n", "val(\"1\")\n");
  EXPECT_FALSE(untyped.built);
  EXPECT_NE(untyped.rendered.find("cannot infer the type of variable 'y'"), std::string::npos)
      << untyped.rendered;
}

}  // namespace
}  // namespace ksmc::engine
