#include "lsp/text.hpp"

#include <gtest/gtest.h>

namespace ksmc::lsp {
namespace {

TEST(LineIndex, AsciiBothWays) {
  const std::string t = "ab\ncd\n";
  LineIndex li(t);
  EXPECT_EQ(li.position(4), (Position{1, 1}));
  EXPECT_EQ(li.offset({1, 1}), 4u);
  EXPECT_EQ(li.offset({1, 99}), 5u);  // past the line's end: the line's end
  EXPECT_EQ(li.offset({7, 0}), t.size());
}

TEST(LineIndex, Utf16CodeUnits) {
  // "ü" is 2 bytes and 1 UTF-16 unit; "😀" is 4 bytes and 2 units (a surrogate pair).
  const std::string t = "ü😀x";
  LineIndex li(t);
  EXPECT_EQ(li.position(2), (Position{0, 1}));
  EXPECT_EQ(li.position(6), (Position{0, 3}));
  EXPECT_EQ(li.offset({0, 3}), 6u);
  EXPECT_EQ(li.position(3), (Position{0, 1}));  // inside a sequence: its start
}

TEST(LineIndex, CrlfLineEndIsNotInTheLine) {
  const std::string t = "ab\r\ncd";
  LineIndex li(t);
  EXPECT_EQ(li.offset({0, 9}), 2u);
  EXPECT_EQ(li.position(5), (Position{1, 1}));
}

TEST(ApplyEdit, ReplacesARange) {
  std::string t = "p(x\nq(y)\n";
  apply_edit(t, {0, 3}, {0, 3}, ")");
  EXPECT_EQ(t, "p(x)\nq(y)\n");
  apply_edit(t, {1, 0}, {2, 0}, "");
  EXPECT_EQ(t, "p(x)\n");
  apply_edit(t, {5, 5}, {0, 0}, "// ");  // reversed and past the end: the whole text
  EXPECT_EQ(t, "// ");
}

}  // namespace
}  // namespace ksmc::lsp
