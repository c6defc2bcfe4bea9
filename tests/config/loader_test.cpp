// Every way a configuration can be wrong, and the message the user gets.
// Catches: silently accepted typos, wrong types coerced, out-of-range values,
// messages that do not say where (file:line:column or the --set override),
// what is wrong and what is allowed, and overrides that bypass validation.
#include "capsflow/config/loader.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "capsflow/core/error.hpp"

using namespace capsflow;
using namespace capsflow::config;

namespace {

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    load_string(text, "case.toml", overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return "";
}

void expect_contains(const std::string& message, const std::vector<std::string>& parts) {
  for (const auto& p : parts) EXPECT_NE(message.find(p), std::string::npos) << "missing '" << p << "' in:\n" << message;
}

}  // namespace

TEST(Loader, EmptyFileGivesAllDefaultsAndNoCapsule) {
  const auto r = load_string("", "case.toml");
  EXPECT_EQ(std::get<Real3>(r.find("domain", "size")->value), (Real3{10.0, 10.0, 10.0}));
  EXPECT_EQ(std::get<Int3>(r.find("grid", "cells")->value), (Int3{64, 64, 64}));
  EXPECT_TRUE(r.find("grid", "cells")->is_default);
  EXPECT_EQ(r.arrays.count("capsule"), 0u);
}

TEST(Loader, GivenValuesKeepTheirOrigin) {
  const auto r = load_string("[flow]\nRe = 0.01\n", "case.toml");
  const Entry* re = r.find("flow", "Re");
  ASSERT_NE(re, nullptr);
  EXPECT_DOUBLE_EQ(std::get<double>(re->value), 0.01);
  EXPECT_EQ(re->origin, "case.toml:2:6");
  EXPECT_FALSE(re->is_default);
}

TEST(Loader, IntegerIsAcceptedForReal) {
  const auto r = load_string("[time]\nt_end = 20\n[domain]\nsize = [20, 10, 10]\n", "case.toml");
  EXPECT_EQ(std::get<double>(r.find("time", "t_end")->value), 20.0);
  EXPECT_EQ(std::get<Real3>(r.find("domain", "size")->value)[0], 20.0);
}

TEST(LoaderErrors, UnknownKeySuggestsTheClosest) {
  expect_contains(error_of("[grid]\ncels = [64, 64, 64]\n"),
                  {"case.toml:2:1", "grid.cels", "unknown key", "did you mean 'cells'"});
}

TEST(LoaderErrors, KeyInTheWrongSectionNamesItsSection) {
  expect_contains(error_of("[grid]\nRe = 1.0\n"), {"grid.Re", "unknown key", "belongs in [flow]"});
}

TEST(LoaderErrors, UnknownSection) {
  expect_contains(error_of("[gird]\ncells = [8, 8, 8]\n"), {"case.toml:1:2", "gird", "unknown section", "did you mean [grid]"});
  expect_contains(error_of("[physics]\nx = 1\n"), {"unknown section", "sections are domain"});
}

TEST(LoaderErrors, WrongTypeSaysWhatWasGotAndWhatIsExpected) {
  expect_contains(error_of("[time]\nt_end = \"ten\"\n"),
                  {"case.toml:2:9", "time.t_end", "must be a number", "got the string \"ten\""});
  expect_contains(error_of("[grid]\ncells = [64, 64]\n"), {"must be an array of 3 integers", "an array of 2 elements"});
  expect_contains(error_of("[grid]\ncells = [64.0, 64, 64]\n"), {"must be an array of 3 integers"});
  expect_contains(error_of("[output]\nevery = 2.5\n"), {"output.every", "must be an integer", "the number 2.5"});
  expect_contains(error_of("[time]\ndt = \"fast\"\n"), {"time.dt", "a number or \"auto\""});
  expect_contains(error_of("grid = 3\n"), {"grid: must be a section [grid]"});
}

TEST(LoaderErrors, OutOfRangeShowsValueAndAllowedRange) {
  expect_contains(error_of("[flow]\nRe = -1\n"), {"case.toml:2:6", "flow.Re = -1.0", "must be >= 0"});
  expect_contains(error_of("[grid]\ncells = [64, 4, 64]\n"), {"grid.cells = [64, 4, 64]", "8 <= x <= 4096"});
  expect_contains(error_of("[[capsule]]\nlevel = 9\n"), {"capsule[0].level = 9", "0 <= x <= 7"});
  expect_contains(error_of("[time]\nt_end = nan\n"), {"time.t_end", "must be > 0"});
  expect_contains(error_of("[domain]\nsize = [10, inf, 10]\n"), {"domain.size", "must be 0.01 <= x <= 10000"});
  expect_contains(error_of("[domain]\nsize = [1e-300, 10, 10]\n"), {"domain.size", "must be 0.01 <= x <= 10000"});
}

TEST(LoaderErrors, BadChoiceListsTheChoices) {
  expect_contains(error_of("[[capsule]]\nlaw = \"hooke\"\n"),
                  {"capsule[0].law = \"hooke\"", "must be one of \"neo_hookean\", \"skalak\" or \"shell\""});
  expect_contains(error_of("[[capsule]]\nlaw = \"shell\"\n"), {"capsule[0].thickness", "required when law = \"shell\""});
}

TEST(LoaderErrors, CapsuleMustBeAnArrayOfTables) {
  expect_contains(error_of("[capsule]\nG = 0.1\n"), {"write [[capsule]]", "not [capsule]"});
}

TEST(LoaderErrors, GAndCaAreExclusive) {
  expect_contains(error_of("[[capsule]]\nG = 0.1\nCa = 0.3\n"), {"capsule[0].Ca", "give either Ca or G, not both"});
  const auto r = load_string("[[capsule]]\nCa = 0.3\n", "case.toml");
  EXPECT_EQ(r.find("capsule", "G", 0), nullptr) << "no default G when Ca is given";
  const auto d = load_string("[[capsule]]\n", "case.toml");
  EXPECT_EQ(std::get<double>(d.find("capsule", "G", 0)->value), 0.1);
}

TEST(LoaderErrors, ConditionalKeys) {
  expect_contains(error_of("[[capsule]]\naxes = [1, 2, 3]\n"), {"capsule[0].axes", "only used with shape = \"ellipsoid\""});
  expect_contains(error_of("[[capsule]]\nshape = \"ellipsoid\"\n"), {"capsule[0].axes", "required when shape = \"ellipsoid\""});
  expect_contains(error_of("[[capsule]]\narea_dilation = 10\n"), {"only used with law = \"skalak\""});
  const auto r = load_string("[[capsule]]\nlaw = \"skalak\"\n", "case.toml");
  EXPECT_EQ(std::get<double>(r.find("capsule", "area_dilation", 0)->value), 1.0);
}

TEST(LoaderErrors, AllProblemsReportedTogetherInFileOrder) {
  const auto msg = error_of("[time]\nt_end = -1\n[grid]\ncels = 1\n[flow]\nRe = \"x\"\n");
  expect_contains(msg, {"3 problems"});
  EXPECT_LT(msg.find("case.toml:2"), msg.find("case.toml:4"));
  EXPECT_LT(msg.find("case.toml:4"), msg.find("case.toml:6"));
}

TEST(LoaderErrors, SyntaxErrorNamesLine) {
  expect_contains(error_of("[grid]\ncells = [64, 64\n"), {"case.toml:", "not valid TOML"});
  expect_contains(error_of("[flow]\nRe = 1\nRe = 2\n"), {"case.toml:3", "not valid TOML"});
}

TEST(LoaderErrors, MissingFileIsAnIoError) {
  EXPECT_THROW(load_file("/nonexistent/capsflow/case.toml"), IoError);
  try {
    load_file("/nonexistent/capsflow/case.toml");
  } catch (const IoError& e) {
    expect_contains(e.what(), {"/nonexistent/capsflow/case.toml", "No such file"});
  }
}

TEST(Overrides, SetValuesAreTypedAndValidated) {
  const auto r = load_string("[[capsule]]\n", "case.toml",
                             {"grid.cells=[96,96,96]", "capsule[0].G=0.2", "capsule.0.shape=biconcave", "time.dt=auto",
                              "flow.Re=1e-3"});
  EXPECT_EQ(std::get<Int3>(r.find("grid", "cells")->value), (Int3{96, 96, 96}));
  EXPECT_EQ(std::get<double>(r.find("capsule", "G", 0)->value), 0.2);
  EXPECT_EQ(std::get<std::string>(r.find("capsule", "shape", 0)->value), "biconcave");
  EXPECT_EQ(r.find("capsule", "G", 0)->origin, "--set capsule[0].G=0.2");
  EXPECT_EQ(std::get<double>(r.find("flow", "Re")->value), 1e-3);
}

TEST(Overrides, ErrorsNameTheOverride) {
  expect_contains(error_of("", {"flow.Re=-2"}), {"--set flow.Re=-2", "flow.Re = -2.0", "must be >= 0"});
  expect_contains(error_of("", {"flow.re=2"}), {"--set flow.re=2", "did you mean 'Re'"});
  expect_contains(error_of("", {"grid.cells=64"}), {"--set grid.cells=64", "array of 3 integers"});
  expect_contains(error_of("", {"nonsense"}), {"--set nonsense", "expected section.key=value"});
  expect_contains(error_of("", {"grid.cells="}), {"expected section.key=value"});
  expect_contains(error_of("", {"a.b.c.d=1"}), {"expected section.key=value"});
  expect_contains(error_of("", {"capsule.G=1"}), {"name the item, e.g. capsule[0].G"});
  expect_contains(error_of("", {"grid[0].cells=[8,8,8]"}), {"[grid] is not a list"});
  expect_contains(error_of("[[capsule]]\n", {"capsule[5].G=1"}), {"has 1 capsule item(s)", "capsule[1] adds one"});
}

TEST(Overrides, OnePastTheLastAddsACapsule) {
  const auto r = load_string("[[capsule]]\n", "case.toml", {"capsule[1].center=[3, 0, 0]"});
  ASSERT_EQ(r.arrays.at("capsule").size(), 2u);
  EXPECT_EQ(std::get<Real3>(r.find("capsule", "center", 1)->value)[0], 3.0);
  EXPECT_EQ(std::get<std::string>(r.find("capsule", "shape", 1)->value), "sphere");
}

TEST(BuiltinDefault, HasOneDefaultCapsule) {
  const auto r = builtin_default();
  ASSERT_EQ(r.arrays.at("capsule").size(), 1u);
  EXPECT_EQ(std::get<std::int64_t>(r.find("capsule", "level", 0)->value), 4);
}

// A run directory's config.toml lists every key its capsflow knew; a later capsflow resumes it
// with the keys added since at their defaults. The fingerprint of the given values is then the
// one the earlier capsflow computed (the canonical lines of the keys it knew), and equals the full
// one for a file that gives every key.
TEST(Loader, FingerprintOfTheGivenValuesIgnoresKeysAddedSince) {
  const std::string full = builtin_default().to_toml();
  const auto whole = load_string(full, "config.toml");
  EXPECT_TRUE(whole.defaulted_keys().empty());
  EXPECT_EQ(whole.continuation_fingerprint_of_given(), whole.continuation_fingerprint());
  // The same file as an earlier capsflow wrote it: without the three keys of the retries.
  std::string earlier;
  std::istringstream in(full);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("on_instability", 0) != 0 && line.rfind("max_substeps", 0) != 0 && line.rfind("substep_window", 0) != 0)
      earlier += line + "\n";
  const auto old = load_string(earlier, "config.toml");
  EXPECT_EQ(old.defaulted_keys(), (std::vector<std::string>{"time.on_instability", "time.max_substeps", "time.substep_window"}));
  EXPECT_EQ(old.continuation_fingerprint(), whole.continuation_fingerprint());  // the same values once defaulted
  EXPECT_NE(old.continuation_fingerprint_of_given(), old.continuation_fingerprint());
  std::string canonical_then;  // what the earlier capsflow hashed: the canonical lines of the keys it knew
  std::istringstream lines(whole.canonical());
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("time.on_instability", 0) != 0 && line.rfind("time.max_substeps", 0) != 0 &&
        line.rfind("time.substep_window", 0) != 0)
      canonical_then += line + "\n";
  EXPECT_EQ(old.canonical(true), canonical_then);
}
