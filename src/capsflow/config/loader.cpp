#include "capsflow/config/loader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <tuple>
#include <toml++/toml.h>

#include "capsflow/config/schema.hpp"
#include "capsflow/core/error.hpp"
#include "capsflow/core/text.hpp"

namespace capsflow::config {

namespace {

// Where a value came from, and a key to list problems in file order.
struct Where {
  std::string text;      // "case.toml:7:9" or "--set grid.cells=64"
  int rank = 0;          // 0: file, 1: override (listed after the file's)
  std::uint32_t line = 0, column = 0;
};

// Collects every problem so the user can fix them all in one go, listed in
// the order of the file (overrides last).
class Problems {
 public:
  void add(const Where& where, const std::string& what) { items_.push_back({where, where.text + ": " + what}); }
  void throw_if_any(const std::string& source) {
    if (items_.empty()) return;
    std::stable_sort(items_.begin(), items_.end(), [](const Item& a, const Item& b) {
      return std::tie(a.where.rank, a.where.line, a.where.column) < std::tie(b.where.rank, b.where.line, b.where.column);
    });
    std::string msg = fmt::format("{} problem{} in {}:", items_.size(), items_.size() == 1 ? "" : "s", source);
    for (const auto& item : items_) msg += "\n  " + item.text;
    throw ConfigError(msg);
  }

 private:
  struct Item {
    Where where;
    std::string text;
  };
  std::vector<Item> items_;
};

// Where a node came from: an override (by key path) or file:line:column.
class Origins {
 public:
  explicit Origins(std::string source) : source_(std::move(source)) {}
  void set_override(const std::string& path, const std::string& text) { overrides_[path] = "--set " + text; }
  Where of(const std::string& path, const toml::source_region& region) const {
    auto it = overrides_.find(path);
    if (it != overrides_.end()) return Where{it->second, 1, 0, 0};
    if (region.begin.line == 0) return Where{source_, 0, 0, 0};
    return Where{fmt::format("{}:{}:{}", source_, region.begin.line, region.begin.column), 0, region.begin.line,
                 region.begin.column};
  }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::map<std::string, std::string> overrides_;
};

std::string describe_node(const toml::node& node) {
  if (auto s = node.value_exact<std::string>()) return fmt::format("the string \"{}\"", *s);
  if (auto i = node.value_exact<std::int64_t>()) return fmt::format("the integer {}", *i);
  if (auto d = node.value_exact<double>()) return fmt::format("the number {}", format_real(*d));
  if (auto b = node.value_exact<bool>()) return *b ? "true" : "false";
  if (auto a = node.as_array()) return fmt::format("an array of {} element{}", a->size(), a->size() == 1 ? "" : "s");
  if (node.is_table()) return "a table";
  return "a date or time";
}

std::optional<double> as_real(const toml::node& node) {
  if (auto d = node.value_exact<double>()) return *d;
  if (auto i = node.value_exact<std::int64_t>()) return static_cast<double>(*i);  // 10 for 10.0
  return std::nullopt;
}

// Converts a node to a value of the wanted kind; nullopt if the type is wrong.
std::optional<Value> convert(const toml::node& node, Kind kind) {
  switch (kind) {
    case Kind::boolean:
      if (auto b = node.value_exact<bool>()) return Value{*b};
      return std::nullopt;
    case Kind::integer:
      if (auto i = node.value_exact<std::int64_t>()) return Value{*i};
      return std::nullopt;
    case Kind::real:
      if (auto x = as_real(node)) return Value{*x};
      return std::nullopt;
    case Kind::choice:
      if (auto s = node.value_exact<std::string>()) return Value{*s};
      return std::nullopt;
    case Kind::real_or_auto:
      if (auto s = node.value_exact<std::string>(); s && *s == "auto") return Value{*s};
      if (auto x = as_real(node)) return Value{*x};
      return std::nullopt;
    case Kind::real3: {
      const auto* a = node.as_array();
      if (!a || a->size() != 3) return std::nullopt;
      Real3 v{};
      for (std::size_t i = 0; i < 3; ++i) {
        auto x = as_real(*a->get(i));
        if (!x) return std::nullopt;
        v[i] = *x;
      }
      return Value{v};
    }
    case Kind::real4: {
      const auto* a = node.as_array();
      if (!a || a->size() != 4) return std::nullopt;
      Real4 v{};
      for (std::size_t i = 0; i < 4; ++i) {
        auto x = as_real(*a->get(i));
        if (!x) return std::nullopt;
        v[i] = *x;
      }
      return Value{v};
    }
    case Kind::integer3: {
      const auto* a = node.as_array();
      if (!a || a->size() != 3) return std::nullopt;
      Int3 v{};
      for (std::size_t i = 0; i < 3; ++i) {
        auto x = a->get(i)->value_exact<std::int64_t>();
        if (!x) return std::nullopt;
        v[i] = *x;
      }
      return Value{v};
    }
  }
  return std::nullopt;
}

// "did you mean" for an unknown key: a close key of the same section, or the
// section where a key of exactly this name lives.
std::string unknown_key_hint(const std::string& key, const SectionSpec& spec) {
  if (auto close = closest_match(key, spec.key_names()); !close.empty())
    return fmt::format("; did you mean '{}'?", close);
  for (const auto& other : schema())
    if (other.find(key)) return fmt::format("; '{}' belongs in [{}{}]", key, other.is_array ? "[" : "",
                                            other.name + (other.is_array ? "]" : ""));
  return fmt::format("; keys of [{}] are {}", spec.name, join_alternatives(spec.key_names(), " and "));
}

struct TableContext {
  const SectionSpec& spec;
  std::string label;  // "grid" or "capsule[1]"
  const Origins& origins;
  Problems& problems;
};

bool condition_holds(const Condition& c, const Table& out) {
  auto it = out.find(c.key);
  return it != out.end() && std::holds_alternative<std::string>(it->second.value) &&
         std::get<std::string>(it->second.value) == c.value;
}

void fill_default(const KeySpec& key, Table& out) {
  if (key.default_value && !out.count(key.name)) out[key.name] = Entry{*key.default_value, "default", true};
}

// Checks conditional and mutually exclusive keys once the plain keys are known.
void apply_key_rules(const TableContext& ctx, const toml::table& table, Table& out) {
  for (const auto& key : ctx.spec.keys) {
    if (key.only_if || !key.exclusive_with.empty()) continue;
    fill_default(key, out);
  }
  for (const auto& key : ctx.spec.keys) {
    const std::string path = ctx.label + "." + key.name;
    const bool given = out.count(key.name) > 0;
    if (key.only_if) {
      const bool allowed = condition_holds(*key.only_if, out);
      if (given && !allowed) {
        const auto* node = table.get(key.name);
        ctx.problems.add(ctx.origins.of(path, node->source()),
                         fmt::format("{}: only used with {} = \"{}\"; remove it or change {}", path,
                                     key.only_if->key, key.only_if->value, key.only_if->key));
        out.erase(key.name);
      } else if (allowed && !given && key.required_if_allowed) {
        ctx.problems.add(ctx.origins.of(path, table.source()),
                         fmt::format("{}: required when {} = \"{}\" ({})", path, key.only_if->key,
                                     key.only_if->value, key.description));
      } else if (allowed) {
        fill_default(key, out);
      }
    }
    if (!key.exclusive_with.empty()) {
      if (given && out.count(key.exclusive_with) && key.name < key.exclusive_with) {
        ctx.problems.add(ctx.origins.of(path, table.get(key.name)->source()),
                         fmt::format("{0}: give either {1} or {2}, not both", ctx.label + "." + key.name,
                                     key.name, key.exclusive_with));
      }
      if (!out.count(key.exclusive_with)) fill_default(key, out);
    }
  }
}

void validate_table(const TableContext& ctx, const toml::table& table, Table& out) {
  for (auto&& [k, node] : table) {
    const std::string key(k.str());
    const std::string path = ctx.label + "." + key;
    const KeySpec* spec = ctx.spec.find(key);
    if (!spec) {
      ctx.problems.add(ctx.origins.of(path, k.source()),
                       fmt::format("{}: unknown key{}", path, unknown_key_hint(key, ctx.spec)));
      continue;
    }
    auto value = convert(node, spec->kind);
    if (!value) {
      ctx.problems.add(ctx.origins.of(path, node.source()),
                       fmt::format("{}: must be {} (got {})", path, kind_description(spec->kind), describe_node(node)));
      continue;
    }
    if (auto why = check_allowed(*spec, *value); !why.empty()) {
      ctx.problems.add(ctx.origins.of(path, node.source()),
                       fmt::format("{} = {}: {}", path, toml_literal(*value), why));
      continue;
    }
    out[key] = Entry{*value, ctx.origins.of(path, node.source()).text, false};
  }
  apply_key_rules(ctx, table, out);
}

std::string unknown_section_hint(const std::string& name) {
  if (auto close = closest_match(name, section_names()); !close.empty())
    return fmt::format("; did you mean [{}]?", close);
  for (const auto& sec : schema())
    if (sec.find(name)) return fmt::format("; '{}' is a key of [{}]", name, sec.name);
  return fmt::format("; sections are {}", join_alternatives(section_names(), " and "));
}

ResolvedConfig validate(const toml::table& root, const Origins& origins) {
  Problems problems;
  ResolvedConfig cfg;
  cfg.source = origins.source();
  for (auto&& [k, node] : root) {
    const std::string name(k.str());
    const SectionSpec* spec = find_section(name);
    if (!spec) {
      problems.add(origins.of(name, k.source()), fmt::format("{}: unknown section{}", name, unknown_section_hint(name)));
      continue;
    }
    if (spec->is_array) {
      const auto* arr = node.as_array();
      if (!arr || !arr->is_array_of_tables()) {
        problems.add(origins.of(name, node.source()),
                     fmt::format("{0}: must be an array of tables: write [[{0}]] (one per {0}), not [{0}]", name));
        continue;
      }
      auto& items = cfg.arrays[name];
      for (std::size_t i = 0; i < arr->size(); ++i) {
        TableContext ctx{*spec, fmt::format("{}[{}]", name, i), origins, problems};
        validate_table(ctx, *arr->get(i)->as_table(), items.emplace_back());
      }
    } else {
      const auto* table = node.as_table();
      if (!table) {
        problems.add(origins.of(name, node.source()),
                     fmt::format("{0}: must be a section [{0}] (got {1})", name, describe_node(node)));
        continue;
      }
      validate_table(TableContext{*spec, name, origins, problems}, *table, cfg.sections[name]);
    }
  }
  // Sections not given at all take their defaults.
  static const toml::table empty;
  for (const auto& spec : schema())
    if (!spec.is_array && !root.contains(spec.name))
      validate_table(TableContext{spec, spec.name, origins, problems}, empty, cfg.sections[spec.name]);
  problems.throw_if_any(origins.source());
  return cfg;
}

// --set PATH=VALUE ------------------------------------------------------------

struct OverridePath {
  std::string section;
  std::optional<std::size_t> index;
  std::string key;
  std::string label() const { return index ? fmt::format("{}[{}].{}", section, *index, key) : section + "." + key; }
};

std::optional<std::size_t> parse_index(const std::string& s) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 6) return std::nullopt;
  return static_cast<std::size_t>(std::stoul(s));
}

// Accepts "sec.key", "sec[i].key" and "sec.i.key".
std::optional<OverridePath> parse_path(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  OverridePath out;
  if (parts.size() == 3) {
    auto idx = parse_index(parts[1]);
    if (!idx) return std::nullopt;
    out.index = idx;
    parts.erase(parts.begin() + 1);
  }
  if (parts.size() != 2 || parts[0].empty() || parts[1].empty()) return std::nullopt;
  out.section = parts[0];
  out.key = parts[1];
  if (auto open = out.section.find('['); open != std::string::npos) {
    if (out.index || out.section.back() != ']') return std::nullopt;
    auto idx = parse_index(out.section.substr(open + 1, out.section.size() - open - 2));
    if (!idx) return std::nullopt;
    out.index = idx;
    out.section.resize(open);
  }
  return out;
}

// The override's value as TOML; a bare word that is not TOML is a string.
toml::table parse_override_value(const std::string& value) {
  try {
    return toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    toml::table t;
    t.insert("v", value);
    return t;
  }
}

void apply_override(toml::table& root, const std::string& text, Origins& origins) {
  const auto eq = text.find('=');
  const auto path = eq == std::string::npos ? std::nullopt : parse_path(text.substr(0, eq));
  if (!path || eq + 1 >= text.size())
    throw ConfigError(fmt::format("--set {}: expected section.key=value or section[i].key=value, "
                                  "e.g. --set grid.cells=[96,96,96] or --set capsule[0].G=0.2",
                                  text));
  const SectionSpec* spec = find_section(path->section);
  // Said here: validation would blame an unknown section on the file (it has no line of it).
  if (!spec)
    throw ConfigError(fmt::format("--set {}: unknown section [{}]{}", text, path->section, unknown_section_hint(path->section)));
  if (spec->is_array != path->index.has_value())
    throw ConfigError(spec->is_array
                          ? fmt::format("--set {}: [[{}]] is a list; name the item, e.g. {}[0].{}", text,
                                        spec->name, spec->name, path->key)
                          : fmt::format("--set {}: [{}] is not a list; drop the index", text, spec->name));
  toml::table* target = nullptr;
  if (path->index) {
    if (!root.contains(path->section)) root.insert(path->section, toml::array{});
    auto* arr = root[path->section].as_array();
    const std::size_t n = arr ? arr->size() : 0;
    if (!arr || *path->index > n)
      throw ConfigError(fmt::format("--set {0}: the configuration has {1} {2} item(s); name one of them "
                                    "or {2}[{1}] adds one",
                                    text, n, path->section));
    if (*path->index == n) arr->push_back(toml::table{});
    target = arr->get(*path->index)->as_table();
    if (!target) throw ConfigError(fmt::format("--set {}: {}[{}] is not a table", text, path->section, *path->index));
  } else {
    if (!root.contains(path->section)) root.insert(path->section, toml::table{});
    target = root[path->section].as_table();
    if (!target) throw ConfigError(fmt::format("--set {}: '{}' is not a section", text, path->section));
  }
  const toml::table parsed = parse_override_value(text.substr(eq + 1));
  parsed.get("v")->visit([&](const auto& node) { target->insert_or_assign(path->key, node); });
  origins.set_override(path->label(), text);
}

ResolvedConfig resolve(toml::table root, std::string source, const std::vector<std::string>& overrides) {
  Origins origins(std::move(source));
  for (const auto& o : overrides) apply_override(root, o, origins);
  return validate(root, origins);
}

toml::table parse_text(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("{}:{}:{}: not valid TOML: {}", source, e.source().begin.line,
                                  e.source().begin.column, e.description()));
  }
}

}  // namespace

ResolvedConfig load_string(std::string_view text, const std::string& source_name,
                           const std::vector<std::string>& overrides) {
  return resolve(parse_text(text, source_name), source_name, overrides);
}

ResolvedConfig load_file(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(fmt::format("cannot read configuration file '{}': {}", path.string(), std::strerror(errno)));
  if (std::filesystem::is_directory(path))
    throw IoError(fmt::format("configuration file '{}' is a directory", path.string()));
  std::stringstream buf;
  buf << in.rdbuf();
  return load_string(buf.str(), path.string(), overrides);
}

ResolvedConfig builtin_default(const std::vector<std::string>& overrides) {
  return load_string("[[capsule]]\n", "the built-in default case", overrides);
}

}  // namespace capsflow::config
