#pragma once
// What the campaign files (SWEEP.toml, BIF.toml) share: the base
// configuration, the output root, concurrency, fixed overrides, and the way
// problems are reported (all at once, file:line:column, unknown keys with a
// suggestion), like the configuration loader. Format in docs/campaigns.md.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

namespace capsflow::app {

class CampaignProblems {
 public:
  void add(const toml::source_region& where, const std::string& what);
  void add(const std::string& what);
  // ConfigError "N problem(s) in FILE:" with one line each.
  void throw_if_any(const std::filesystem::path& file) const;
  bool empty() const { return items_.empty(); }

 private:
  std::vector<std::string> items_;
};

struct CampaignCommon {
  std::filesystem::path file;         // the campaign file
  std::filesystem::path base;         // base configuration (resolved against the file's folder)
  std::filesystem::path out;          // output root
  int jobs = 1;                       // concurrent runs
  std::optional<int> threads;         // OpenMP threads per run
  std::vector<std::string> fixed;     // --set overrides applied to every run
};

// Reads and parses a campaign file (ConfigError for invalid TOML, IoError
// when unreadable).
toml::table parse_campaign_file(const std::filesystem::path& file);

// The shared keys; `own_keys` are the other top-level keys this kind of file
// accepts. Unknown keys and bad values go to `problems`. `default_out`:
// used when the file has no `out` (relative to the current directory).
CampaignCommon read_campaign_common(const toml::table& root, const std::filesystem::path& file,
                                    const std::vector<std::string>& own_keys, const std::filesystem::path& default_out,
                                    CampaignProblems& problems);

// A TOML value as the text of a --set value (strings quoted), and as plain
// text for file names and CSV cells (strings unquoted).
std::string set_literal(const toml::node& node);
std::string plain_text(const toml::node& node);

// A positive number (integer or float) or nullopt.
std::optional<double> positive_number(const toml::node* node);

}  // namespace capsflow::app
