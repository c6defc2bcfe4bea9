// Catches: a user guide that has drifted from the code. docs/config-reference.md
// must be exactly what `capsflow config explain --format markdown` prints
// (regenerate it with `make docs`), and every key must appear in it.
#include "capsflow/config/explain.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "capsflow/config/schema.hpp"

using namespace capsflow::config;

TEST(Explain, ReferenceDocMatchesTheSchema) {
  std::ifstream in(std::string(CAPSFLOW_SOURCE_DIR) + "/docs/config-reference.md");
  ASSERT_TRUE(in) << "docs/config-reference.md is missing; run `make docs`";
  std::stringstream buf;
  buf << in.rdbuf();
  EXPECT_EQ(buf.str(), explain_markdown()) << "docs/config-reference.md is stale; run `make docs`";
}

TEST(Explain, EveryKeyIsListedInBothFormats) {
  const std::string md = explain_markdown();
  const std::string text = explain_text();
  for (const auto& sec : schema()) {
    for (const auto& key : sec.keys) {
      EXPECT_NE(md.find("| `" + key.name + "` |"), std::string::npos) << key.name;
      EXPECT_NE(text.find("  " + key.name + " = "), std::string::npos) << key.name;
    }
  }
}
