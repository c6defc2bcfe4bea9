#include "capsflow/config/resolved.hpp"

#include <fmt/format.h>

#include <cstdint>

#include "capsflow/config/schema.hpp"

namespace capsflow::config {

const Entry* ResolvedConfig::find(const std::string& section, const std::string& key, int index) const {
  const Table* table = nullptr;
  if (index < 0) {
    auto it = sections.find(section);
    if (it != sections.end()) table = &it->second;
  } else {
    auto it = arrays.find(section);
    if (it != arrays.end() && static_cast<std::size_t>(index) < it->second.size()) table = &it->second[index];
  }
  if (!table) return nullptr;
  auto kt = table->find(key);
  return kt == table->end() ? nullptr : &kt->second;
}

namespace {

void write_table(std::string& out, const SectionSpec& spec, const Table& table) {
  for (const auto& key : spec.keys) {
    auto it = table.find(key.name);
    if (it == table.end()) continue;
    std::string comment = key.description;
    if (!key.unit.empty() && key.unit != "1") comment = fmt::format("[{}] {}", key.unit, comment);
    if (it->second.is_default) comment += " (default)";
    out += fmt::format("{} = {}  # {}\n", key.name, toml_literal(it->second.value), comment);
  }
}

}  // namespace

std::string ResolvedConfig::to_toml() const {
  std::string out = fmt::format(
      "# capsflow configuration, schema version {}, resolved from {}\n"
      "# Every key that applies is listed; \"(default)\" marks values not given.\n",
      schema_version, source);
  for (const auto& note : notes) out += "# " + note + "\n";
  for (const auto& spec : schema()) {
    if (spec.is_array) {
      auto it = arrays.find(spec.name);
      if (it == arrays.end()) continue;
      for (const auto& table : it->second) {
        out += fmt::format("\n[[{}]]\n", spec.name);
        write_table(out, spec, table);
      }
    } else {
      auto it = sections.find(spec.name);
      if (it == sections.end()) continue;
      out += fmt::format("\n[{}]\n", spec.name);
      write_table(out, spec, it->second);
    }
  }
  return out;
}

std::string ResolvedConfig::canonical(bool without_defaults) const {
  std::string out;
  const auto emit = [&out, without_defaults](const SectionSpec& spec, const Table& table, const std::string& label) {
    for (const auto& key : spec.keys)
      if (auto it = table.find(key.name); it != table.end() && !(without_defaults && it->second.is_default))
        out += fmt::format("{}.{} = {}\n", label, key.name, toml_literal(it->second.value));
  };
  for (const auto& spec : schema()) {
    if (spec.is_array) {
      if (auto it = arrays.find(spec.name); it != arrays.end())
        for (std::size_t i = 0; i < it->second.size(); ++i) emit(spec, it->second[i], fmt::format("{}[{}]", spec.name, i));
    } else if (auto it = sections.find(spec.name); it != sections.end()) {
      emit(spec, it->second, spec.name);
    }
  }
  return out;
}

namespace {
std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a offset basis
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;  // FNV prime
  }
  return fmt::format("{:016x}", h);
}
}  // namespace

std::string ResolvedConfig::fingerprint() const { return fnv1a_hex(canonical()); }

namespace {
std::string without_t_end(std::string text) {
  const std::size_t at = text.find("time.t_end = ");
  if (at != std::string::npos) text.erase(at, text.find('\n', at) - at + 1);
  return text;
}
}  // namespace

std::string ResolvedConfig::continuation_fingerprint() const { return fnv1a_hex(without_t_end(canonical())); }

std::string ResolvedConfig::fingerprint_of_given() const { return fnv1a_hex(canonical(true)); }

std::string ResolvedConfig::continuation_fingerprint_of_given() const {
  return fnv1a_hex(without_t_end(canonical(true)));
}

std::vector<std::string> ResolvedConfig::defaulted_keys() const {
  std::vector<std::string> out;
  for (const auto& spec : schema()) {
    const auto add = [&](const Table& table, const std::string& label) {
      for (const auto& key : spec.keys)
        if (auto it = table.find(key.name); it != table.end() && it->second.is_default)
          out.push_back(fmt::format("{}.{}", label, key.name));
    };
    if (spec.is_array) {
      if (auto it = arrays.find(spec.name); it != arrays.end())
        for (std::size_t i = 0; i < it->second.size(); ++i) add(it->second[i], fmt::format("{}[{}]", spec.name, i));
    } else if (auto it = sections.find(spec.name); it != sections.end()) {
      add(it->second, spec.name);
    }
  }
  return out;
}

namespace {
bool same_values(const Table& a, const Table& b) {
  if (a.size() != b.size()) return false;
  for (const auto& [k, e] : a) {
    auto it = b.find(k);
    if (it == b.end() || !(it->second.value == e.value)) return false;
  }
  return true;
}
}  // namespace

bool ResolvedConfig::operator==(const ResolvedConfig& other) const {
  if (sections.size() != other.sections.size() || arrays.size() != other.arrays.size()) return false;
  for (const auto& [name, t] : sections) {
    auto it = other.sections.find(name);
    if (it == other.sections.end() || !same_values(t, it->second)) return false;
  }
  for (const auto& [name, v] : arrays) {
    auto it = other.arrays.find(name);
    if (it == other.arrays.end() || it->second.size() != v.size()) return false;
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!same_values(v[i], it->second[i])) return false;
  }
  return true;
}

}  // namespace capsflow::config
