// Catches: wrong edit distances (typo suggestions that point at the wrong key
// or miss an obvious one) and suggestions for words that are not typos.
#include "capsflow/core/text.hpp"

#include <gtest/gtest.h>

using namespace capsflow;

TEST(EditDistance, KnownValues) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("cels", "cells"), 1u);
  EXPECT_EQ(edit_distance("flaw", "lawn"), 2u);
  EXPECT_EQ(edit_distance("gird", "grid"), 1u);  // adjacent swap counts once
  EXPECT_EQ(edit_distance("ca", "abc"), 3u);     // optimal string alignment, not full Damerau
}

TEST(ClosestMatch, SuggestsTyposOnly) {
  const std::vector<std::string> keys{"cells", "size", "Re", "viscosity_ratio"};
  EXPECT_EQ(closest_match("cels", keys), "cells");
  EXPECT_EQ(closest_match("re", keys), "Re");                      // case only
  EXPECT_EQ(closest_match("szie", keys), "size");
  EXPECT_EQ(closest_match("viscosity_raito", keys), "viscosity_ratio");
  EXPECT_EQ(closest_match("temperature", keys), "");               // not a typo of anything
  EXPECT_EQ(closest_match("x", keys), "");
}

TEST(JoinAlternatives, Separators) {
  EXPECT_EQ(join_alternatives({}), "");
  EXPECT_EQ(join_alternatives({"a"}), "a");
  EXPECT_EQ(join_alternatives({"a", "b"}), "a or b");
  EXPECT_EQ(join_alternatives({"a", "b", "c"}, " and "), "a, b and c");
}
