// Catches: resolved configs that do not load back to the same numbers
// (reals printed with too few digits, integers printed as floats or back).
#include "capsflow/config/value.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

using namespace capsflow::config;

TEST(FormatReal, RoundTripsExactly) {
  for (double x : {0.1, 1.0 / 3.0, 1e-300, 6.02214076e23, -2.5, 10.0, 0.0, 0.30000000000000004}) {
    const std::string s = format_real(x);
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), x) << s;
    EXPECT_NE(s.find_first_of(".e"), std::string::npos) << s << " would read back as an integer";
  }
}

TEST(TomlLiteral, EachKind) {
  EXPECT_EQ(toml_literal(Value{true}), "true");
  EXPECT_EQ(toml_literal(Value{std::int64_t{64}}), "64");
  EXPECT_EQ(toml_literal(Value{10.0}), "10.0");
  EXPECT_EQ(toml_literal(Value{std::string("a\"b")}), "\"a\\\"b\"");
  EXPECT_EQ(toml_literal(Value{Real3{1.0, 0.5, 2.0}}), "[1.0, 0.5, 2.0]");
  EXPECT_EQ(toml_literal(Value{Int3{96, 64, 32}}), "[96, 64, 32]");
}
