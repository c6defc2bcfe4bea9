#pragma once
// A small writer for flat JSON objects (summary.json): keys in insertion
// order, strings escaped per RFC 8259, numbers that round-trip.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace capsflow::io {

class JsonObject {
 public:
  JsonObject& set(const std::string& key, const std::string& value);
  JsonObject& set(const std::string& key, const char* value) { return set(key, std::string(value)); }
  JsonObject& set(const std::string& key, double value);
  JsonObject& set(const std::string& key, std::int64_t value);
  JsonObject& set(const std::string& key, int value) { return set(key, static_cast<std::int64_t>(value)); }
  JsonObject& set(const std::string& key, bool value);
  JsonObject& set(const std::string& key, const JsonObject& value);
  JsonObject& set(const std::string& key, const std::vector<JsonObject>& values);  // an array of objects
  JsonObject& set(const std::string& key, const std::vector<double>& values);      // an array of numbers

  std::string dump(int indent = 2) const;

 private:
  JsonObject& set_raw(const std::string& key, std::string json);
  std::vector<std::pair<std::string, std::string>> members_;  // key, JSON text
};

std::string json_string(const std::string& s);  // quoted and escaped

}  // namespace capsflow::io
