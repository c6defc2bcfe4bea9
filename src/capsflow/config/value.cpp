#include "capsflow/config/value.hpp"

#include <fmt/format.h>

namespace capsflow::config {

const char* kind_description(Kind kind) {
  switch (kind) {
    case Kind::boolean: return "true or false";
    case Kind::integer: return "an integer";
    case Kind::real: return "a number";
    case Kind::choice: return "a string";
    case Kind::real3: return "an array of 3 numbers";
    case Kind::integer3: return "an array of 3 integers";
    case Kind::real_or_auto: return "a number or \"auto\"";
    case Kind::real4: return "an array of 4 numbers";
  }
  return "?";
}

const char* kind_short_name(Kind kind) {
  switch (kind) {
    case Kind::boolean: return "bool";
    case Kind::integer: return "integer";
    case Kind::real: return "real";
    case Kind::choice: return "string";
    case Kind::real3: return "real[3]";
    case Kind::integer3: return "integer[3]";
    case Kind::real_or_auto: return "real or \"auto\"";
    case Kind::real4: return "real[4]";
  }
  return "?";
}

std::string format_real(double x) {
  // fmt's default formatting is the shortest round-trip representation;
  // TOML needs a '.' or an exponent to keep it a float.
  std::string s = fmt::format("{}", x);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

namespace {
std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}
}  // namespace

std::string toml_literal(const Value& value) {
  struct Visitor {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return fmt::format("{}", i); }
    std::string operator()(double x) const { return format_real(x); }
    std::string operator()(const std::string& s) const { return quote(s); }
    std::string operator()(const Real3& v) const {
      return fmt::format("[{}, {}, {}]", format_real(v[0]), format_real(v[1]), format_real(v[2]));
    }
    std::string operator()(const Int3& v) const { return fmt::format("[{}, {}, {}]", v[0], v[1], v[2]); }
    std::string operator()(const Real4& v) const {
      return fmt::format("[{}, {}, {}, {}]", format_real(v[0]), format_real(v[1]), format_real(v[2]), format_real(v[3]));
    }
  };
  return std::visit(Visitor{}, value);
}

}  // namespace capsflow::config
