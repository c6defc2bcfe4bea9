// JSON reader. Catches: summary.json as capsflow writes it not read back
// (round trip through JsonObject), wrong numbers, escapes or nesting, paths
// that do not follow arrays, and malformed text accepted silently.
#include "capsflow/io/json_reader.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "capsflow/core/error.hpp"
#include "capsflow/io/json_writer.hpp"

using namespace capsflow::io;

TEST(JsonReader, RoundTripOfTheWriter) {
  JsonObject motion;
  motion.set("regime", "swinging").set("period", 12.5).set("tank_treading_frequency", std::nan(""));
  JsonObject cap;
  cap.set("D", 0.25).set("theta", -0.125).set("motion", motion).set("centroid", std::vector<double>{1, -2, 3e-5});
  JsonObject top;
  top.set("status", "finished").set("steps", std::int64_t{42}).set("ok", true).set("capsules", std::vector<JsonObject>{cap, cap});
  for (int indent : {2, -1}) {
    const auto v = parse_json(top.dump(indent), "summary.json");
    EXPECT_EQ(v.find("status")->as_string(), "finished");
    EXPECT_EQ(v.find("steps")->as_number(), 42.0);
    EXPECT_EQ(v.find("ok")->as_bool(), true);
    ASSERT_NE(v.at_path("capsules.1.motion.regime"), nullptr);
    EXPECT_EQ(v.at_path("capsules.1.motion.regime")->as_string(), "swinging");
    EXPECT_EQ(v.at_path("capsules.0.motion.period")->as_number(), 12.5);
    EXPECT_TRUE(v.at_path("capsules.0.motion.tank_treading_frequency")->is_null());
    EXPECT_EQ(v.at_path("capsules.0.centroid.2")->as_number(), 3e-5);
    EXPECT_EQ(v.at_path("capsules.0.theta")->as_number(), -0.125);
    EXPECT_EQ(v.at_path("capsules.2"), nullptr);
    EXPECT_EQ(v.at_path("pair.outcome"), nullptr);
  }
}

TEST(JsonReader, StringsAndNumbers) {
  const auto v = parse_json(R"({"s": "a\"b\\c\n\u00e9\ud83d\ude00", "n": [-0, 1.5e3, -2E-2, 0.25], "e": {}, "a": []})", "t");
  EXPECT_EQ(v.find("s")->as_string(), "a\"b\\c\n\xc3\xa9\xf0\x9f\x98\x80");
  const auto& n = v.find("n")->items();
  ASSERT_EQ(n.size(), 4u);
  EXPECT_EQ(n[1].as_number(), 1500.0);
  EXPECT_EQ(n[2].as_number(), -0.02);
  EXPECT_TRUE(v.find("e")->is_object());
  EXPECT_TRUE(v.find("a")->items().empty());
  EXPECT_FALSE(v.find("s")->as_number());
}

TEST(JsonReader, MalformedTextIsRefusedWithAPosition) {
  for (const char* bad : {"", "{", "{\"a\" 1}", "{\"a\": 1,}", "[1 2]", "{\"a\": tru}", "01", "1.", "\"abc", "{} x",
                          "{a: 1}"}) {
    EXPECT_THROW(parse_json(bad, "bad.json"), capsflow::IoError) << bad;
  }
  try {
    parse_json("{\n  \"a\": 1,\n  \"b\": ]\n}", "s.json");
    FAIL();
  } catch (const capsflow::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("s.json:3:8"), std::string::npos) << e.what();
  }
}
