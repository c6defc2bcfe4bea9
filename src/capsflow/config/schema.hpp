#pragma once
// The configuration schema: every key capsflow accepts, with its type,
// allowed values, default, unit and a one-line description. This table is the
// single source of truth for validation, for the resolved config written to a
// run directory and for `capsflow config explain` (docs/config-reference.md).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "capsflow/config/value.hpp"

namespace capsflow::config {

// Bumped on any incompatible change of a key's name or meaning (see
// docs/user-guide.md, "Configuration versions").
inline constexpr int schema_version = 1;

// Bounds for numbers (each component of an array); open or closed.
struct Range {
  std::optional<double> min, max;
  bool min_open = false, max_open = false;
  bool contains(double x) const;
  std::string describe() const;  // e.g. "> 0", "0 ... 7", "" when unbounded
};

// A key that is only allowed when another key of the same table has a value.
struct Condition {
  std::string key;
  std::string value;
};

struct KeySpec {
  std::string name;
  Kind kind;
  std::string unit;         // "a", "1/shear rate", "1" for dimensionless, "" for none
  std::string description;  // one line
  std::optional<Value> default_value;  // filled in when absent (and allowed)
  Range range;
  std::vector<std::string> choices;    // for Kind::choice
  std::optional<Condition> only_if;    // key forbidden unless this holds
  bool required_if_allowed = false;    // with only_if: must be given when allowed
  std::string exclusive_with;          // at most one of the two; default only if neither
  std::string note;                    // longer remark for the reference
};

struct SectionSpec {
  std::string name;
  bool is_array;  // [[name]] (array of tables) instead of [name]
  std::string description;
  std::vector<KeySpec> keys;

  const KeySpec* find(std::string_view key) const;
  std::vector<std::string> key_names() const;
};

const std::vector<SectionSpec>& schema();
const SectionSpec* find_section(std::string_view name);
std::vector<std::string> section_names();

// Checks a value of the right kind against range and choices; returns "" if
// allowed, else what is allowed ("must be > 0", "must be one of ...").
std::string check_allowed(const KeySpec& key, const Value& value);

}  // namespace capsflow::config
