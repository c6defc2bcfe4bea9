#pragma once
// Runs the cases of a campaign (sweep, bifurcate) as child processes of the
// capsflow executable, `capsflow run BASE --out DIR --set k=v ...`, at most
// `jobs` at once. A case whose summary.json says `finished` with the
// fingerprint of its configuration is not run again (campaigns resume);
// a failed case is reported and the others go on.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace capsflow::app {

struct CaseSpec {
  std::string name;                    // also the run directory's name under the campaign root
  std::filesystem::path run_dir;
  std::vector<std::string> overrides;  // --set key.path=value, applied to the base configuration
  std::string fingerprint;             // of the configuration the case will run (summary.json's config_fingerprint)
};

enum class CaseStatus { finished, reused, failed };
const char* to_string(CaseStatus);

struct CaseOutcome {
  CaseSpec spec;
  CaseStatus status = CaseStatus::failed;
  int exit_code = 0;          // of the child (128 + signal when killed)
  double wall_seconds = 0;    // of the child as measured here (0 when reused)
  std::string message;        // the failure: the last line the child wrote to its log
};

struct RunnerOptions {
  std::filesystem::path executable;  // the capsflow binary; campaigns use /proc/self/exe
  std::filesystem::path base_config;
  int jobs = 1;                      // concurrent children
  std::optional<int> threads;        // --threads per child
  std::filesystem::path log_dir;     // the children's stdout+stderr: LOG_DIR/<name>.log
};

// The options of a campaign's runner: this executable, the campaign's base,
// jobs and threads, and the children's logs in OUT/logs.
struct CampaignCommon;
RunnerOptions campaign_runner_options(const CampaignCommon& common);

// Whether run_dir/summary.json says finished with this fingerprint; or finished by an earlier
// capsflow that did not know some keys yet, when run_dir/config.toml (which lists every key that
// capsflow knew, and has the summary's fingerprint over them) gives this fingerprint with the new
// keys at their defaults. So adding a key does not make every finished case of a campaign run again.
bool case_is_finished(const std::filesystem::path& run_dir, const std::string& fingerprint);

// The fingerprint of base + overrides as `capsflow run` will compute it;
// throws ConfigError for an invalid combination (unknown key, bad value).
std::string case_fingerprint(const std::filesystem::path& base_config, const std::vector<std::string>& overrides);

// A pool of children: submit cases, then collect them one at a time.
class CaseRunner {
 public:
  explicit CaseRunner(RunnerOptions options);
  ~CaseRunner();  // waits for the children still running
  CaseRunner(const CaseRunner&) = delete;
  CaseRunner& operator=(const CaseRunner&) = delete;

  void submit(CaseSpec spec);
  // The next completed case (a reused one at once); nullopt when none is
  // queued or running.
  std::optional<CaseOutcome> wait_next();
  std::size_t pending() const { return queue_.size() + running_.size() + ready_.size(); }

 private:
  struct Running {
    CaseSpec spec;
    double started;
  };
  void start_queued();
  RunnerOptions options_;
  std::vector<CaseSpec> queue_;
  std::map<int, Running> running_;  // by pid
  std::vector<CaseOutcome> ready_;
};

// All of `cases`, in submission order of completion; `on_done` is called
// after each.
template <class F>
std::vector<CaseOutcome> run_all(CaseRunner& runner, const std::vector<CaseSpec>& cases, F&& on_done) {
  for (const auto& c : cases) runner.submit(c);
  std::vector<CaseOutcome> out;
  while (auto o = runner.wait_next()) {
    out.push_back(*o);
    on_done(out.back());
  }
  return out;
}

// A value as a piece of a file name: letters, digits and . - + kept, the rest _.
std::string filesystem_safe(const std::string& text);

}  // namespace capsflow::app
