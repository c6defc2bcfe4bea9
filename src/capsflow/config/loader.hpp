#pragma once
// Reads a TOML configuration, applies --set overrides and validates every key
// against the schema, filling in defaults. All problems found are reported
// together in one ConfigError (one line each, naming file:line:column or the
// override, the key, the bad value and what is allowed).
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "capsflow/config/resolved.hpp"

namespace capsflow::config {

// `overrides` are "key.path=value" strings as given to --set, e.g.
// "grid.cells=[96,96,96]", "capsule[0].G=0.2" (also "capsule.0.G=0.2"),
// "capsule[0].shape=biconcave" (bare words are strings). Naming the item
// one past the last capsule adds a capsule.
ResolvedConfig load_file(const std::filesystem::path& path, const std::vector<std::string>& overrides = {});
ResolvedConfig load_string(std::string_view text, const std::string& source_name,
                           const std::vector<std::string>& overrides = {});

// The built-in default case: every default and one capsule with its defaults.
ResolvedConfig builtin_default(const std::vector<std::string>& overrides = {});

}  // namespace capsflow::config
