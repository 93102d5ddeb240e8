// `.db` evidence and query lists.

#include <gtest/gtest.h>

#include "tests/grammar/parse_helpers.hpp"

namespace ksmc::grammar {
namespace {

using testing::message_lines;
using Truth = ast::EvidenceAtom::Truth;

struct DbResult {
  SourceManager sources;
  Diagnostics diags;
  ast::DbFile file;
  std::string errors;
};

DbResult parse_db(const std::string& text) {
  DbResult r;
  auto f = parse_db_text("e.db", text, r.sources, r.diags);
  if (f) r.file = std::move(*f);
  r.errors = message_lines(r.diags.render(r.sources));
  return r;
}

TEST(DbParser, AtomsTruthSoftEvidenceDomains) {
  auto r = parse_db(
      "// evidence\nperson = {Ann, Bob}\nsmokes(Ann)\n!smokes(Bob)\n?friends(Ann, Bob)\n"
      "0.7 cancer(Ann)\nshape(c, round)\np(\"a b\", 0.001, 34).\n");
  ASSERT_EQ(r.errors, "");
  ASSERT_EQ(r.file.databases.size(), 1u);
  const auto& db = r.file.databases[0];
  ASSERT_EQ(db.domains.size(), 1u);
  EXPECT_EQ(db.domains[0].type, "person");
  EXPECT_EQ(db.domains[0].constants.size(), 2u);
  ASSERT_EQ(db.atoms.size(), 6u);
  EXPECT_EQ(db.atoms[0].predicate, "smokes");
  EXPECT_EQ(db.atoms[0].truth, Truth::True);
  EXPECT_EQ(db.atoms[1].truth, Truth::False);
  EXPECT_EQ(db.atoms[2].truth, Truth::Unknown);
  EXPECT_TRUE(db.atoms[3].soft);
  EXPECT_DOUBLE_EQ(db.atoms[3].probability, 0.7);
  // Every argument in evidence is a constant, whatever its case.
  EXPECT_EQ(db.atoms[4].args[0].kind, ast::Term::Kind::Constant);
  EXPECT_EQ(db.atoms[4].args[1].name, "round");
  EXPECT_TRUE(db.atoms[5].args[0].quoted);
  EXPECT_EQ(db.atoms[5].args[1].name, "0.001");
  EXPECT_EQ(db.atoms[1].loc, (SourceLoc{0, 4, 1}));
}

TEST(DbParser, SeveralDatabasesAndFunctionMappings) {
  auto r = parse_db("p(A)\n---\np(B)\nC = motherOf(A)\n----\n");
  ASSERT_EQ(r.errors, "");
  ASSERT_EQ(r.file.databases.size(), 3u);
  EXPECT_EQ(r.file.databases[0].atoms.size(), 1u);
  ASSERT_EQ(r.file.databases[1].atoms.size(), 2u);
  const auto& m = r.file.databases[1].atoms[1];
  EXPECT_TRUE(m.is_function);
  EXPECT_EQ(m.predicate, "motherOf");
  EXPECT_EQ(m.function_value.name, "C");
  EXPECT_EQ(m.args[0].name, "A");
  EXPECT_TRUE(r.file.databases[2].atoms.empty());
  EXPECT_EQ(r.file.databases[1].loc, (SourceLoc{0, 2, 1}));
}

TEST(DbParser, ErrorsAreLocatedAndRecovered) {
  auto r = parse_db("p(A)\np(A\nq(B) x\n%r(C)\n1.5 p(A)\np()\n");
  EXPECT_EQ(r.errors,
            "e.db:2:4: error: expected ')' to close '(' opened at 2:2\n"
            "e.db:3:6: error: unexpected 'x' after the atom\n"
            "e.db:4:1: error: unknown character '%'\n"
            "e.db:5:1: error: soft evidence probability must be between 0 and 1\n");
  // p() is the atom of a zero-argument predicate.
  EXPECT_EQ(r.file.databases[0].atoms.size(), 2u);
}

TEST(DbParser, UnterminatedCommentInDb) {
  auto r = parse_db("p(A)\n/* open\np(B)\n");
  EXPECT_EQ(r.errors, "e.db:2:1: error: unterminated comment: '/*' has no matching '*/'\n");
}

TEST(QueryParser, ListAndFile) {
  SourceManager sm;
  Diagnostics d;
  auto q = parse_query_text("-q", "smokes,friends(Anna,x)", sm, d);
  ASSERT_TRUE(q);
  ASSERT_FALSE(d.has_errors()) << d.render(sm);
  ASSERT_EQ(q->size(), 2u);
  EXPECT_EQ((*q)[0].predicate, "smokes");
  EXPECT_FALSE((*q)[0].has_args);
  EXPECT_TRUE((*q)[1].has_args);
  EXPECT_EQ((*q)[1].args[0].kind, ast::Term::Kind::Constant);
  EXPECT_EQ((*q)[1].args[1].kind, ast::Term::Kind::Variable);
  EXPECT_EQ((*q)[1].loc, (SourceLoc{0, 1, 8}));

  auto f = parse_query_text("query.db", "Cancer(x)\n//Smokes\n\ncategory(p, x), other\n", sm, d);
  ASSERT_TRUE(f);
  ASSERT_FALSE(d.has_errors()) << d.render(sm);
  ASSERT_EQ(f->size(), 3u);
  EXPECT_EQ((*f)[2].predicate, "other");
  EXPECT_EQ((*f)[1].loc.line, 4u);
}

TEST(QueryParser, Errors) {
  SourceManager sm;
  Diagnostics d;
  parse_query_text("-q", "smokes,friends(Anna", sm, d);
  parse_query_text("-q", "smokes;", sm, d);
  parse_query_text("-q", "smokes,,friends", sm, d);
  parse_query_text("-q", "smokes friends", sm, d);
  EXPECT_EQ(message_lines(d.render(sm)),
            "-q:1:20: error: expected ')' to close '(' opened at 1:15\n"
            "-q:1:7: error: unknown character ';'\n"
            "-q:1:8: error: expected a query atom or predicate after ',', found ','\n"
            "-q:1:8: error: unexpected 'friends' after the query item; expected ',' or the end "
            "of the line\n");
}

}  // namespace
}  // namespace ksmc::grammar
