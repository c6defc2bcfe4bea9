// Catches: a schema entry whose default violates its own range or choices
// (the built-in case would be rejected), duplicate names, keys without a
// description or unit, and broken range logic (open vs closed bounds, NaN).
#include "capsflow/config/schema.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "capsflow/config/config.hpp"

using namespace capsflow::config;

TEST(Range, OpenClosedAndNonFinite) {
  const Range positive{0.0, std::nullopt, true, false};
  EXPECT_FALSE(positive.contains(0.0));
  EXPECT_TRUE(positive.contains(1e-300));
  const Range closed{0.0, 7.0, false, false};
  EXPECT_TRUE(closed.contains(0.0));
  EXPECT_TRUE(closed.contains(7.0));
  EXPECT_FALSE(closed.contains(7.5));
  EXPECT_FALSE(Range{}.contains(std::nan("")));
  EXPECT_FALSE(Range{}.contains(std::numeric_limits<double>::infinity()));
  EXPECT_EQ(positive.describe(), "> 0");
  EXPECT_EQ(closed.describe(), "0 <= x <= 7");
}

TEST(Schema, DefaultsSatisfyTheirOwnRules) {
  for (const auto& sec : schema()) {
    for (const auto& key : sec.keys) {
      if (!key.default_value) continue;
      EXPECT_EQ(check_allowed(key, *key.default_value), "") << sec.name << "." << key.name;
    }
  }
}

TEST(Schema, NamesUniqueAndDocumented) {
  std::set<std::string> sections;
  for (const auto& sec : schema()) {
    EXPECT_TRUE(sections.insert(sec.name).second) << "duplicate section " << sec.name;
    EXPECT_FALSE(sec.description.empty()) << sec.name;
    std::set<std::string> keys;
    for (const auto& key : sec.keys) {
      EXPECT_TRUE(keys.insert(key.name).second) << "duplicate key " << sec.name << "." << key.name;
      EXPECT_FALSE(key.description.empty()) << sec.name << "." << key.name;
      if (key.kind == Kind::real || key.kind == Kind::real3 || key.kind == Kind::real_or_auto) {
        EXPECT_FALSE(key.unit.empty()) << sec.name << "." << key.name << " is a number without a unit";
      }
      if (key.kind == Kind::choice) {
        EXPECT_FALSE(key.choices.empty()) << sec.name << "." << key.name;
      }
      if (key.only_if) {
        EXPECT_NE(sec.find(key.only_if->key), nullptr) << sec.name << "." << key.name;
      }
      if (!key.exclusive_with.empty()) {
        const KeySpec* other = sec.find(key.exclusive_with);
        ASSERT_NE(other, nullptr) << sec.name << "." << key.name;
        EXPECT_EQ(other->exclusive_with, key.name) << "exclusivity must be declared on both keys";
      }
    }
  }
}

TEST(Schema, ChoicesMatchTheEnumsTheSimulationUses) {
  for (const auto& [path, names] : enum_choices()) {
    const auto dot = path.find('.');
    const SectionSpec* sec = find_section(path.substr(0, dot));
    ASSERT_NE(sec, nullptr) << path;
    const KeySpec* key = sec->find(path.substr(dot + 1));
    ASSERT_NE(key, nullptr) << path;
    EXPECT_EQ(key->choices, names) << path;
  }
}

TEST(Schema, CheckAllowedExplainsWhatIsAllowed) {
  const KeySpec* shape = find_section("capsule")->find("shape");
  EXPECT_EQ(check_allowed(*shape, Value{std::string("cube")}),
            "must be one of \"sphere\", \"ellipsoid\" or \"biconcave\"");
  const KeySpec* cells = find_section("grid")->find("cells");
  EXPECT_EQ(check_allowed(*cells, Value{Int3{64, 4, 64}}), "every component must be 8 <= x <= 4096");
  const KeySpec* dt = find_section("time")->find("dt");
  EXPECT_EQ(check_allowed(*dt, Value{std::string("auto")}), "");
  EXPECT_EQ(check_allowed(*dt, Value{-1.0}), "must be > 0 or \"auto\"");
}
