#include "format/format.hpp"

#include <gtest/gtest.h>

namespace ksmc::format {
namespace {

std::optional<std::string> fmt(const std::string& text, FileKind kind = FileKind::Mln,
                               grammar::Dialect dialect = grammar::Dialect::Alchemy) {
  grammar::SourceManager sources;
  grammar::Diagnostics diags;
  FormatOptions options;
  options.dialect = dialect;
  return format_source("test.mln", text, kind, options, sources, diags);
}

TEST(Format, SpacesAroundConnectivesAndAfterCommas) {
  EXPECT_EQ(
      *fmt("smokes(person)\nfriends(person,person)\n1.5  friends( x,y )^smokes(x)=>smokes(y)\n"),
      "smokes(person)\nfriends(person, person)\n1.5 friends(x, y) ^ smokes(x) => smokes(y)\n");
}

TEST(Format, KeepsEveryParenthesisAndComment) {
  const std::string in =
      "// header comment\np(t)\nq(t)\n\n\n\n/* block\n   comment */\n"
      "2 (p(x) v q(x))  ^ !p(x) // trailing\n";
  EXPECT_EQ(*fmt(in),
            "// header comment\np(t)\nq(t)\n\n/* block\n   comment */\n"
            "2 (p(x) v q(x)) ^ !p(x) // trailing\n");
}

TEST(Format, AlignsWeightsWithinAGroup) {
  const std::string in = "p(t)\nq(t)\n1.5 p(x)\n-0.25 q(x)\n10 p(x) => q(x)\n\n3 q(x)\n";
  EXPECT_EQ(*fmt(in), "p(t)\nq(t)\n1.5   p(x)\n-0.25 q(x)\n10    p(x) => q(x)\n\n3 q(x)\n");
}

TEST(Format, IndentsContinuationLines) {
  const std::string in = "p(t)\nq(t)\n1 p(x) ^\nq(x)\n   => p(x)\n";
  EXPECT_EQ(*fmt(in), "p(t)\nq(t)\n1 p(x) ^\n    q(x)\n    => p(x)\n");
}

TEST(Format, HardFormulasQuantifiersAndEquality) {
  const std::string in = "p(t)\nq(t,t)\nEXIST y,z (q(x,y) ^ y!=z) .\np(x)^x = y=>q(x,y).\n";
  EXPECT_EQ(*fmt(in), "p(t)\nq(t, t)\nEXIST y, z (q(x, y) ^ y != z).\np(x) ^ x = y => q(x, y).\n");
}

TEST(Format, PracmlnNotEqualStaysOneOperator) {
  EXPECT_EQ(*fmt("p(t)\n1 p(x) ^ (x=/=y) ^ p(y)\n"), "p(t)\n1 p(x) ^ (x =/= y) ^ p(y)\n");
}

TEST(Format, KeepsCrlfLineEnds) {
  EXPECT_EQ(*fmt("p(t)\r\n1 p(x)  \r\n\r\n\r\n2 p(A)\r\n"), "p(t)\r\n1 p(x)\r\n\r\n2 p(A)\r\n");
}

TEST(Format, NonAsciiNamesAndStrings) {
  EXPECT_EQ(*fmt("größe(Ding)\n1 größe(\"Würfel α\")\n"), "größe(Ding)\n1 größe(\"Würfel α\")\n");
}

TEST(Format, EvidenceAlignsSoftProbabilities) {
  const std::string in =
      "person = { Anna ,Bob }\nfriends(Anna,Bob)\n!smokes( Bob )\n0.7 cancer(Anna)\n"
      "0.25  cancer(Bob)\n---\n?smokes(Anna)\n";
  EXPECT_EQ(*fmt(in, FileKind::Db),
            "person = {Anna, Bob}\nfriends(Anna, Bob)\n!smokes(Bob)\n0.7  cancer(Anna)\n"
            "0.25 cancer(Bob)\n---\n?smokes(Anna)\n");
}

TEST(Format, IsIdempotent) {
  const std::string in = "p(t)\nq(t)\n 1.5 p(x)=>q(x)  // c\n\n\n  -2 q(x) v\n\n p(x)\n";
  auto once = fmt(in);
  ASSERT_TRUE(once);
  EXPECT_EQ(fmt(*once), once);
}

TEST(Format, OrIsAConnectiveButAPredicateVIsNot) {
  EXPECT_EQ(*fmt("v(t)\np(t)\n1 v(x)v p(x)\n"), "v(t)\np(t)\n1 v(x) v p(x)\n");
}

TEST(Format, RefusesAFileWithErrors) {
  grammar::SourceManager sources;
  grammar::Diagnostics diags;
  EXPECT_FALSE(format_source("bad.mln", "p(t)\n1 p(x\n", FileKind::Mln, {}, sources, diags));
  EXPECT_TRUE(diags.has_errors());
}

TEST(Format, DialectDecidesNothingAboutLayout) {
  const std::string in = "p(t)\nq(t)\n1 p(x)^q(x) v p(x)\n";
  EXPECT_EQ(*fmt(in, FileKind::Mln, grammar::Dialect::Pracmln),
            "p(t)\nq(t)\n1 p(x) ^ q(x) v p(x)\n");
}

TEST(Format, KindOfPath) {
  EXPECT_EQ(kind_of_path("a/b.db"), FileKind::Db);
  EXPECT_EQ(kind_of_path("a/b.DB"), FileKind::Db);
  EXPECT_EQ(kind_of_path("a/b.mln"), FileKind::Mln);
}

}  // namespace
}  // namespace ksmc::format
