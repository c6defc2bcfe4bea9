#pragma once
// A configuration after validation: every key of the schema that applies has
// a value (given or default), each remembering where it came from so that
// later checks can name the file and line or the --set override.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "capsflow/config/value.hpp"

namespace capsflow::config {

struct Entry {
  Value value;
  std::string origin;  // "case.toml:7:9", "--set grid.cells=[96,96,96]" or "default"
  bool is_default = false;
};

using Table = std::map<std::string, Entry>;

struct ResolvedConfig {
  std::string source;                                  // file name, or a description of the built-in case
  std::map<std::string, Table> sections;               // [name]
  std::map<std::string, std::vector<Table>> arrays;    // [[name]]
  std::vector<std::string> notes;                      // comment lines for to_toml (not values)

  // The entry of `key` in section `section` (item `index` of an array section),
  // or nullptr when absent.
  const Entry* find(const std::string& section, const std::string& key, int index = -1) const;

  // TOML text in schema order, each key commented with unit and description;
  // loading it gives back the same configuration.
  std::string to_toml() const;

  // "section.key = literal" lines in schema order (capsules as capsule[i].key):
  // the values alone, independent of file name, layout, comments and origins.
  // without_defaults: only the values the configuration gives, not the defaults filled in.
  std::string canonical(bool without_defaults = false) const;
  // 64-bit FNV-1a hash of canonical(), printed as 16 hex digits; a checkpoint
  // carries it so that it is never resumed under another configuration.
  std::string fingerprint() const;
  // The fingerprint without time.t_end: what a resumed run must share with
  // the run it continues (extending t_end is allowed).
  std::string continuation_fingerprint() const;
  // The same over the values the configuration gives: for a run directory's config.toml (which
  // lists every key its capsflow knew) the fingerprint that capsflow computed, so that a run
  // started before keys were added resumes with them at their defaults (defaulted_keys()).
  std::string continuation_fingerprint_of_given() const;
  // fingerprint() over the values the configuration gives (time.t_end included): for a finished
  // run directory's config.toml, the fingerprint its capsflow wrote into summary.json.
  std::string fingerprint_of_given() const;
  // "section.key" of the values filled in from the schema's defaults, in schema order.
  std::vector<std::string> defaulted_keys() const;

  bool operator==(const ResolvedConfig& other) const;  // values only, not origins
};

}  // namespace capsflow::config
