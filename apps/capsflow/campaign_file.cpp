#include "campaign_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "capsflow/config/value.hpp"
#include "capsflow/core/error.hpp"
#include "capsflow/core/text.hpp"

namespace fs = std::filesystem;

namespace capsflow::app {

void CampaignProblems::add(const toml::source_region& where, const std::string& what) {
  items_.push_back(where.begin.line ? fmt::format("{}:{}: {}", where.begin.line, where.begin.column, what) : what);
}
void CampaignProblems::add(const std::string& what) { items_.push_back(what); }

void CampaignProblems::throw_if_any(const fs::path& file) const {
  if (items_.empty()) return;
  std::string msg = fmt::format("{} problem{} in {}:", items_.size(), items_.size() == 1 ? "" : "s", file.string());
  for (const auto& item : items_) msg += "\n  " + item;
  throw ConfigError(msg);
}

toml::table parse_campaign_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in || fs::is_directory(file))
    throw IoError(fmt::format("cannot read campaign file '{}': {}", file.string(),
                              fs::is_directory(file) ? "it is a directory" : std::strerror(errno)));
  std::stringstream buf;
  buf << in.rdbuf();
  try {
    return toml::parse(buf.str(), file.string());
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("{}:{}:{}: not valid TOML: {}", file.string(), e.source().begin.line,
                                  e.source().begin.column, e.description()));
  }
}

std::string set_literal(const toml::node& node) {
  if (auto s = node.value_exact<std::string>()) return config::toml_literal(config::Value{*s});
  if (auto i = node.value_exact<std::int64_t>()) return fmt::format("{}", *i);
  if (auto d = node.value_exact<double>()) return config::format_real(*d);
  if (auto b = node.value_exact<bool>()) return *b ? "true" : "false";
  if (const auto* a = node.as_array()) {
    std::string out = "[";
    for (std::size_t i = 0; i < a->size(); ++i) {
      if (i) out += ",";
      out += set_literal(*a->get(i));
    }
    return out + "]";
  }
  return "";
}

std::string plain_text(const toml::node& node) {
  if (auto s = node.value_exact<std::string>()) return *s;
  if (auto d = node.value_exact<double>()) return fmt::format("{}", *d);
  return set_literal(node);
}

std::optional<double> positive_number(const toml::node* node) {
  if (!node) return std::nullopt;
  std::optional<double> x;
  if (auto d = node->value_exact<double>()) x = *d;
  if (auto i = node->value_exact<std::int64_t>()) x = static_cast<double>(*i);
  return x && *x > 0 ? x : std::nullopt;
}

namespace {

std::optional<int> count_key(const toml::table& root, const std::string& key, CampaignProblems& problems) {
  const auto* node = root.get(key);
  if (!node) return std::nullopt;
  const auto i = node->value_exact<std::int64_t>();
  if (!i || *i < 1 || *i > 4096) {
    problems.add(node->source(), fmt::format("{}: must be an integer from 1 to 4096", key));
    return std::nullopt;
  }
  return static_cast<int>(*i);
}

}  // namespace

CampaignCommon read_campaign_common(const toml::table& root, const fs::path& file, const std::vector<std::string>& own_keys,
                                    const fs::path& default_out, CampaignProblems& problems) {
  std::vector<std::string> allowed{"base", "out", "jobs", "threads", "set"};
  allowed.insert(allowed.end(), own_keys.begin(), own_keys.end());
  for (auto&& [k, node] : root) {
    const std::string key(k.str());
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    const auto close = closest_match(key, allowed);
    problems.add(k.source(), close.empty() ? fmt::format("{}: unknown key; keys are {}", key, join_alternatives(allowed, " and "))
                                           : fmt::format("{}: unknown key; did you mean '{}'?", key, close));
  }
  CampaignCommon c;
  c.file = file;
  if (const auto* b = root.get("base"); !b) {
    problems.add("base: missing; give the base configuration file (relative to this file)");
  } else if (auto s = b->value_exact<std::string>(); !s || s->empty()) {
    problems.add(b->source(), "base: must be the file name of the base configuration (a string)");
  } else {
    c.base = fs::path(*s).is_absolute() ? fs::path(*s) : file.parent_path() / *s;
    if (!fs::is_regular_file(c.base))
      problems.add(b->source(), fmt::format("base = \"{}\": no such file ({})", *s, c.base.string()));
  }
  c.out = default_out;
  if (const auto* o = root.get("out")) {
    if (auto s = o->value_exact<std::string>(); s && !s->empty()) c.out = *s;
    else problems.add(o->source(), "out: must be a directory name (a string)");
  }
  c.jobs = count_key(root, "jobs", problems).value_or(1);
  c.threads = count_key(root, "threads", problems);
  if (const auto* s = root.get("set")) {
    const auto* arr = s->as_array();
    bool ok = arr != nullptr;
    if (arr)
      for (const auto& item : *arr) {
        auto text = item.value_exact<std::string>();
        if (!text || text->find('=') == std::string::npos) ok = false;
        else c.fixed.push_back(*text);
      }
    if (!ok) problems.add(s->source(), "set: must be a list of \"key.path=value\" strings, e.g. [\"time.t_end=40\"]");
  }
  return c;
}

}  // namespace capsflow::app
