// Tests of scene/model/constant_name.cpp: object ids -> MLN constants.
#include "scene/model/constant_name.hpp"

#include <gtest/gtest.h>

namespace ksmc::scene {
namespace {

TEST(ConstantName, ValidIdsAreKept) {
  for (const char* id : {"1", "0", "12", "T", "Cup_1", "A1b2", "9lives"}) {
    EXPECT_TRUE(is_valid_mln_constant(id)) << id;
    EXPECT_EQ(mln_constant_for_id(id), id);
  }
}

TEST(ConstantName, InvalidIdsAreMapped) {
  EXPECT_EQ(mln_constant_for_id("cup-1"), "Cup_1");
  EXPECT_EQ(mln_constant_for_id("cup"), "Cup");
  EXPECT_EQ(mln_constant_for_id("_a"), "O_a");
  EXPECT_EQ(mln_constant_for_id("-"), "O_");
  EXPECT_EQ(mln_constant_for_id("big box"), "Big_box");
  EXPECT_EQ(mln_constant_for_id("Mug.2"), "Mug_2");
  for (const char* id : {"cup-1", "cup", "_a", "big box", "Mug.2", "x"})
    EXPECT_FALSE(is_valid_mln_constant(id)) << id;
  // Every result is itself a valid constant.
  for (const char* id : {"cup-1", "_a", "-", "é", "a b c"})
    EXPECT_TRUE(is_valid_mln_constant(mln_constant_for_id(id))) << id;
}

}  // namespace
}  // namespace ksmc::scene
