// The lexical pre-pass: comment blanking, statement splitting, token helpers.

#include "grammar/scan.hpp"

#include <gtest/gtest.h>

namespace ksmc::grammar::detail {
namespace {

std::vector<std::string> statements(const std::string& text) {
  std::vector<ScanError> errors;
  std::string blanked = blank_comments(text, errors);
  std::vector<std::string> out;
  for (auto r : split_mln_statements(blanked))
    out.push_back(blanked.substr(r.begin, r.end - r.begin));
  return out;
}

TEST(Scan, HasCommentOrBomSaysWhenBlankingChangesNothing) {
  for (const std::string text : {"p(A)\nq(B)\n", "w(1/2)", "a/b", ""}) {
    std::vector<ScanError> errors;
    EXPECT_FALSE(has_comment_or_bom(text)) << text;
    EXPECT_EQ(blank_comments(text, errors), text);
  }
  EXPECT_TRUE(has_comment_or_bom("p(A) // x"));
  EXPECT_TRUE(has_comment_or_bom("p(A) /* x */"));
  EXPECT_TRUE(has_comment_or_bom("\xEF\xBB\xBFp(A)"));
  EXPECT_TRUE(
      has_comment_or_bom("p(A)\n/"
                         "/"));
}

TEST(Scan, BlankCommentsKeepsOffsets) {
  std::vector<ScanError> errors;
  std::string text = "a // x\nb /* y\nz */ c \"//q\"\n";
  std::string out = blank_comments(text, errors);
  EXPECT_TRUE(errors.empty());
  EXPECT_EQ(out.size(), text.size());
  EXPECT_EQ(out, "a     \nb     \n     c \"//q\"\n");
}

TEST(Scan, ByteOrderMarksAreWhiteSpace) {
  std::vector<ScanError> errors;
  EXPECT_EQ(blank_comments("\xEF\xBB\xBFp(t)\n\xEF\xBB\xBFq \"\xEF\xBB\xBF\"", errors),
            "   p(t)\n   q \"\xEF\xBB\xBF\"");
}

TEST(Scan, UnterminatedBlockComment) {
  std::vector<ScanError> errors;
  std::string out = blank_comments("a\n  /* x\ny", errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].offset, 4u);
  EXPECT_EQ(out, "a\n      \n ");
}

TEST(Scan, StatementContinuation) {
  EXPECT_EQ(statements("a ^\n\n b\nc\n=> d\ne v\nf\n(g\nh)\ni"),
            (std::vector<std::string>{"a ^\n\n b", "c\n=> d", "e v\nf", "(g\nh)", "i"}));
  // An open parenthesis does not continue over a blank line.
  EXPECT_EQ(statements("(a\n\nb"), (std::vector<std::string>{"(a", "b"}));
  // A variable named v at the end is not taken for 'v' unless it stands alone.
  EXPECT_EQ(statements("p(v)\nq"), (std::vector<std::string>{"p(v)", "q"}));
}

TEST(Scan, DbStatementsAreLines) {
  std::vector<ScanError> errors;
  std::string b = blank_comments("p(A ^\nq(B)\nt = {A,\n B}\n", errors);
  auto rs = split_db_statements(b);
  ASSERT_EQ(rs.size(), 3u);
  EXPECT_EQ(b.substr(rs[2].begin, rs[2].end - rs[2].begin), "t = {A,\n B}");
}

TEST(Scan, Tokens) {
  std::string s = "p(x) =>  q(x)";
  EXPECT_EQ(previous_token(s, 0, 9), "=>");
  EXPECT_EQ(token_at(s, 7, s.size()), "q");
  EXPECT_EQ(token_at(s, 4, s.size()), "=>");
  EXPECT_EQ(find_open_paren("a(b(c) d", 0, 8), std::optional<std::size_t>(1));
  EXPECT_EQ(find_open_paren("a(b)", 0, 4), std::nullopt);
}

TEST(Scan, CheckStatement) {
  auto check = [](const std::string& s) {
    auto e = check_mln_statement(s, StatementRange{0, s.size()});
    return e ? std::to_string(e->offset) + ": " + e->message : std::string("ok");
  };
  EXPECT_EQ(check("1 p(x) => q(x) <=> r(Kellogg's, ja!_, V-_M, a.b)"), "ok");
  EXPECT_EQ(check("x =/= y ^ x != z"), "ok");
  EXPECT_EQ(check("p(x) ~ q"), "5: unknown character '~'");
  EXPECT_EQ(check("p(x) \x01"), "5: unknown character 0x01");
}

}  // namespace
}  // namespace ksmc::grammar::detail
