// The fast reader of plain evidence lines (grammar/db_simple_line.hpp) against the X3 grammar:
// on every line it accepts, the grammar must read the same atom at the same locations; the lines
// it declines go to the grammar, so declining is always safe.

#include "grammar/db_simple_line.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "grammar/source.hpp"

namespace ksmc::grammar::detail {
namespace {

struct Outcome {
  bool fast = false, grammar = false, grammar_threw = false;
  ast::EvidenceAtom fast_atom, grammar_atom;
};

Outcome read_both(const std::string& line) {
  SourceManager sources;
  const std::uint32_t file = sources.add("t.db", line);
  const std::vector<std::uint32_t> lines = line_starts(line);
  ParseContext pc{line.data(), file, &sources, Dialect::Alchemy, nullptr, lines};
  Outcome o;
  const char* first = line.data();
  const char* last = line.data() + line.size();
  o.fast = parse_simple_evidence(pc, first, last, o.fast_atom);
  try {
    DbLine db;
    o.grammar = parse_db_line(pc, first, last, db) && db.kind == DbLine::Kind::Atom;
    o.grammar_atom = db.atom;
  } catch (const SyntaxError&) {
    o.grammar_threw = true;
  }
  return o;
}

void expect_same(const std::string& line) {
  SCOPED_TRACE("line: '" + line + "'");
  const Outcome o = read_both(line);
  if (!o.fast) return;
  ASSERT_TRUE(o.grammar) << "the fast reader accepted a line the grammar rejects";
  EXPECT_EQ(o.fast_atom, o.grammar_atom);
  EXPECT_EQ(o.fast_atom.loc, o.grammar_atom.loc);
  ASSERT_EQ(o.fast_atom.args.size(), o.grammar_atom.args.size());
  for (std::size_t i = 0; i < o.fast_atom.args.size(); ++i) {
    EXPECT_EQ(o.fast_atom.args[i].loc, o.grammar_atom.args[i].loc) << "argument " << i;
  }
}

TEST(DbSimpleLine, ReadsThePlainShapes) {
  for (const char* line :
       {"Friends(P0,P103)", "!p(A,B)", "?p( A , B ).", "p(A)  .", "! p(A)", "p (A)",
        "  \tSmokes(Anna)\r\n", "p(Kellogg's)", "p(ja!_)", "p(FLAKES_00.000_)", "p(Voll-_Milch_)",
        "p(D_-B_Weissman)", "\xc3\xbc(\xc3\x84)", "p(a,b)", "_p(_A1)"}) {
    SCOPED_TRACE(line);
    EXPECT_TRUE(read_both(line).fast);
    expect_same(line);
  }
}

TEST(DbSimpleLine, LeavesEverythingElseToTheGrammar) {
  for (const char* line :
       {"0.5 p(A)", "p(\"A b\")", "p(12)",     "p(-1)",  "p(A,)",  "p(,A)",   "p(A",   "p()",
        "p",        "p.",         "p(A)(B)",   "p(A) x", "p(A)..", "p(A!)",   "p(A.)", "p(A-)",
        "C = f(A)", "t = {A, B}", "p(A) p(B)", "!",      "",       "p(A,,B)", "p(A B)"}) {
    SCOPED_TRACE(line);
    EXPECT_FALSE(read_both(line).fast);
  }
}

TEST(DbSimpleLine, AgreesWithTheGrammarOnRandomLines) {
  // Lines over the characters that matter to both readers; most are malformed.
  const std::string alphabet = "pA_1'!.-?(), \t\"\xc3";
  std::mt19937 rng(7);
  int accepted = 0;
  for (int n = 0; n < 20000; ++n) {
    std::string line = rng() % 2 == 0 ? "p(" : "";
    const std::size_t len = rng() % 12;
    for (std::size_t i = 0; i < len; ++i) line += alphabet[rng() % alphabet.size()];
    if (rng() % 2 == 0) line += ")";
    accepted += read_both(line).fast ? 1 : 0;
    expect_same(line);
    if (HasFailure()) return;
  }
  EXPECT_GT(accepted, 100);  // the comparison saw accepted lines, not only rejections
}

}  // namespace
}  // namespace ksmc::grammar::detail
