#pragma once
// Values of configuration keys: the few types a capsflow config uses.
#include <array>
#include <cstdint>
#include <string>
#include <variant>

namespace capsflow::config {

using Real3 = std::array<double, 3>;
using Int3 = std::array<std::int64_t, 3>;
using Real4 = std::array<double, 4>;  // e.g. an orientation: rotation axis x, y, z and angle
using Value = std::variant<bool, std::int64_t, double, std::string, Real3, Int3, Real4>;

// The kinds of key; `choice` is a string from a fixed list, `real_or_auto`
// a positive number or the string "auto".
enum class Kind { boolean, integer, real, choice, real3, integer3, real_or_auto, real4 };

// Human name of a kind for messages, e.g. "an array of 3 numbers".
const char* kind_description(Kind kind);
// Short name for the reference table, e.g. "real[3]".
const char* kind_short_name(Kind kind);

// TOML literal that parses back to the same value (reals round-trip exactly).
std::string toml_literal(const Value& value);

// A real in the shortest form that parses back to the same double.
std::string format_real(double x);

}  // namespace capsflow::config
