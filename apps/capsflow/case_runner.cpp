#include "case_runner.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>

#include "campaign_file.hpp"
#include "capsflow/config/config.hpp"
#include "capsflow/config/loader.hpp"
#include "capsflow/core/error.hpp"
#include "capsflow/io/json_reader.hpp"

namespace fs = std::filesystem;

namespace capsflow::app {

namespace {

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The last non-empty line of a child's log: its error message.
std::string last_line(const fs::path& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

// fork + exec of `capsflow run`, stdout and stderr into the log file.
int spawn(const RunnerOptions& opt, const CaseSpec& spec) {
  std::vector<std::string> args{opt.executable.string(), "run", opt.base_config.string(), "--out", spec.run_dir.string(),
                                "--force"};
  if (opt.threads) {
    args.emplace_back("--threads");
    args.push_back(std::to_string(*opt.threads));
  }
  for (const auto& o : spec.overrides) {
    args.emplace_back("--set");
    args.push_back(o);
  }
  const fs::path log = opt.log_dir / (spec.name + ".log");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int pid = fork();
  if (pid < 0) throw IoError(fmt::format("cannot start case {}: fork failed: {}", spec.name, std::strerror(errno)));
  if (pid == 0) {
    // In the child: only async-signal-safe calls until exec.
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    const int devnull = open("/dev/null", O_RDONLY);
    if (devnull >= 0) dup2(devnull, STDIN_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

}  // namespace

const char* to_string(CaseStatus s) {
  switch (s) {
    case CaseStatus::finished: return "finished";
    case CaseStatus::reused: return "reused";
    case CaseStatus::failed: return "failed";
  }
  return "failed";
}

RunnerOptions campaign_runner_options(const CampaignCommon& common) {
  RunnerOptions ro;
  ro.executable = fs::read_symlink("/proc/self/exe");
  ro.base_config = common.base;
  ro.jobs = common.jobs;
  ro.threads = common.threads;
  ro.log_dir = common.out / "logs";
  return ro;
}

bool case_is_finished(const fs::path& run_dir, const std::string& fingerprint) {
  const fs::path file = run_dir / "summary.json";
  if (!fs::exists(file)) return false;
  try {
    const auto j = io::read_json_file(file);
    const auto* status = j.find("status");
    const auto* fp = j.find("config_fingerprint");
    if (!status || status->as_string() != "finished" || !fp) return false;
    if (fp->as_string() == fingerprint) return true;
    const fs::path config = run_dir / "config.toml";
    if (!fs::exists(config)) return false;
    const auto resolved = config::load_file(config);
    return resolved.fingerprint_of_given() == fp->as_string() && resolved.fingerprint() == fingerprint;
  } catch (const IoError&) {
    return false;  // unreadable: run it again
  } catch (const ConfigError&) {
    return false;  // a config.toml this capsflow cannot read: run it again
  }
}

std::string case_fingerprint(const fs::path& base_config, const std::vector<std::string>& overrides) {
  return config::build(config::load_file(base_config, overrides)).resolved.fingerprint();
}

std::string filesystem_safe(const std::string& text) {
  std::string out;
  for (char c : text) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                      c == '-' || c == '+' || c == '_';
    out += keep ? c : '_';
  }
  return out.empty() ? "_" : out;
}

CaseRunner::CaseRunner(RunnerOptions options) : options_(std::move(options)) {
  if (options_.jobs < 1) options_.jobs = 1;
  fs::create_directories(options_.log_dir);
}

CaseRunner::~CaseRunner() {
  for (const auto& [pid, r] : running_) {
    int status = 0;
    waitpid(pid, &status, 0);
  }
}

void CaseRunner::submit(CaseSpec spec) {
  if (case_is_finished(spec.run_dir, spec.fingerprint)) {
    CaseOutcome o;
    o.spec = std::move(spec);
    o.status = CaseStatus::reused;
    ready_.push_back(std::move(o));
    return;
  }
  queue_.push_back(std::move(spec));
}

void CaseRunner::start_queued() {
  while (!queue_.empty() && static_cast<int>(running_.size()) < options_.jobs) {
    CaseSpec spec = std::move(queue_.front());
    queue_.erase(queue_.begin());
    fs::create_directories(spec.run_dir.parent_path());
    const int pid = spawn(options_, spec);
    running_.emplace(pid, Running{std::move(spec), now_seconds()});
  }
}

std::optional<CaseOutcome> CaseRunner::wait_next() {
  if (!ready_.empty()) {
    CaseOutcome o = std::move(ready_.front());
    ready_.erase(ready_.begin());
    return o;
  }
  start_queued();
  while (!running_.empty()) {
    int status = 0;
    const int pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw IoError(fmt::format("waiting for the cases failed: {}", std::strerror(errno)));
    }
    const auto it = running_.find(pid);
    if (it == running_.end()) continue;  // not one of ours
    CaseOutcome o;
    o.spec = std::move(it->second.spec);
    o.wall_seconds = now_seconds() - it->second.started;
    running_.erase(it);
    o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    // The run's own verdict: a zero exit and a finished summary.
    o.status = o.exit_code == 0 && case_is_finished(o.spec.run_dir, o.spec.fingerprint) ? CaseStatus::finished
                                                                                         : CaseStatus::failed;
    if (o.status == CaseStatus::failed) {
      o.message = last_line(options_.log_dir / (o.spec.name + ".log"));
      if (o.exit_code == 127 && o.message.empty()) o.message = "could not execute " + options_.executable.string();
      if (o.exit_code == 0) o.message = "exited 0 but its summary.json does not say finished with the expected fingerprint";
    }
    start_queued();
    return o;
  }
  return std::nullopt;
}

}  // namespace capsflow::app
