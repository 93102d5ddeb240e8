// SourceManager: locations, lines, the line index, and freeing a file's text (issue 18).
#include "grammar/source.hpp"

#include <gtest/gtest.h>

namespace ksmc::grammar {
namespace {

TEST(SourceManager, LocatesOffsetsAndReturnsLines) {
  SourceManager sm;
  const std::uint32_t f = sm.add("a.db", "p(A)\n\nq(B, C)\r\nr(D)");
  EXPECT_EQ(sm.locate(f, 0), (SourceLoc{f, 1, 1}));
  EXPECT_EQ(sm.locate(f, 5), (SourceLoc{f, 2, 1}));
  EXPECT_EQ(sm.locate(f, 9), (SourceLoc{f, 3, 4}));
  EXPECT_EQ(sm.locate(f, 15), (SourceLoc{f, 4, 1}));
  EXPECT_EQ(sm.line(f, 3), "q(B, C)");
  EXPECT_EQ(sm.line(f, 4), "r(D)");
  EXPECT_EQ(sm.line(f, 5), "");
  const std::vector<std::uint32_t> starts{0, 5, 6, 15};
  EXPECT_EQ(std::vector<std::uint32_t>(sm.line_starts(f).begin(), sm.line_starts(f).end()), starts);
}

TEST(SourceManager, ReleasedTextKeepsTheNameAndLocatesNowhere) {
  SourceManager sm;
  const std::uint32_t model = sm.add("m.mln", "Smokes(p)\n");
  const std::uint32_t db = sm.add("e.db", "Smokes(A)\nSmokes(B)\n");
  sm.release_text(db);
  EXPECT_EQ(sm.name(db), "e.db");
  EXPECT_TRUE(sm.text(db).empty());
  EXPECT_EQ(sm.line(db, 1), "");
  EXPECT_TRUE(sm.line_starts(db).empty());
  EXPECT_FALSE(sm.locate(db, 3).valid());
  // The other files are untouched.
  EXPECT_EQ(sm.line(model, 1), "Smokes(p)");
  EXPECT_EQ(sm.locate(model, 7), (SourceLoc{model, 1, 8}));
}

}  // namespace
}  // namespace ksmc::grammar
