#include "capsflow/io/json_writer.hpp"

#include <fmt/format.h>

#include <cmath>

namespace capsflow::io {

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) out += fmt::format("\\u{:04x}", c);
        else out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

JsonObject& JsonObject::set_raw(const std::string& key, std::string json) {
  for (auto& m : members_)
    if (m.first == key) {
      m.second = std::move(json);
      return *this;
    }
  members_.emplace_back(key, std::move(json));
  return *this;
}

JsonObject& JsonObject::set(const std::string& key, const std::string& value) { return set_raw(key, json_string(value)); }
// JSON has no NaN or infinity; null says "no number".
JsonObject& JsonObject::set(const std::string& key, double value) {
  return set_raw(key, std::isfinite(value) ? fmt::format("{}", value) : "null");
}
JsonObject& JsonObject::set(const std::string& key, std::int64_t value) { return set_raw(key, fmt::format("{}", value)); }
JsonObject& JsonObject::set(const std::string& key, bool value) { return set_raw(key, value ? "true" : "false"); }
JsonObject& JsonObject::set(const std::string& key, const JsonObject& value) { return set_raw(key, value.dump(-1)); }

JsonObject& JsonObject::set(const std::string& key, const std::vector<JsonObject>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) out += ',';
    out += values[i].dump(-1);
  }
  return set_raw(key, out + "]");
}

JsonObject& JsonObject::set(const std::string& key, const std::vector<double>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) out += ',';
    out += std::isfinite(values[i]) ? fmt::format("{}", values[i]) : std::string("null");
  }
  return set_raw(key, out + "]");
}

std::string JsonObject::dump(int indent) const {
  if (members_.empty()) return "{}";
  const bool pretty = indent >= 0;
  const std::string pad(pretty ? static_cast<std::size_t>(indent) : 0, ' ');
  std::string out = pretty ? "{\n" : "{";
  for (std::size_t i = 0; i < members_.size(); ++i) {
    out += pad + json_string(members_[i].first) + (pretty ? ": " : ":") + members_[i].second;
    if (i + 1 < members_.size()) out += pretty ? ",\n" : ",";
  }
  return out + (pretty ? "\n}\n" : "}");
}

}  // namespace capsflow::io
