// A tiny suspension run through the real binary. Catches: a generated
// suspension that does not run, capsules that lose volume, a run that
// cannot be resumed bit for bit from its config.toml (which must not pack
// again), and `capsflow analyze` failing on a real run directory.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

namespace fs = std::filesystem;

namespace {

int capsflow(const std::string& args, std::string* output = nullptr) {
  const std::string cmd = std::string(CAPSFLOW_EXE) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return -1;
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  if (output) *output = out;
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Volume column of capsules.csv per capsule: first and last value.
std::map<int, std::pair<double, double>> volumes(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  std::size_t iv = 0, ic = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == "volume") iv = i;
    if (names[i] == "capsule") ic = i;
  }
  std::map<int, std::pair<double, double>> out;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    const int c = std::stoi(cells[ic]);
    const double v = std::stod(cells[iv]);
    if (!out.count(c)) out[c] = {v, v};
    out[c].second = v;
  }
  return out;
}

}  // namespace

TEST(SuspensionRun, VolumesHoldAndAResumeIsBitwiseTheSame) {
  const fs::path dir = fs::temp_directory_path() / ("capsflow_suspension_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "case.toml") << "[domain]\nsize = [6.0, 4.0, 6.0]\n[grid]\ncells = [24, 16, 24]\n"
                                      "[flow]\nRe = 0.001\n[time]\ndt = 0.02\nt_end = 0.2\n"
                                      "[output]\nevery = 2\nmembranes_every = 0\n"
                                      "[suspension]\ncount = 3\nwall_gap = 0.55\nseed = 4\n"
                                      "[[capsule]]\nshape = \"biconcave\"\nlevel = 2\n";
  const std::string c = (dir / "case.toml").string();
  std::string out;
  ASSERT_EQ(capsflow("run " + c + " --threads 2 --out " + (dir / "whole").string(), &out), 0) << out;
  ASSERT_EQ(capsflow("run " + c + " --threads 2 --set time.t_end=0.12 --out " + (dir / "parts").string(), &out), 0) << out;
  ASSERT_EQ(capsflow("resume " + (dir / "parts").string() + " --threads 2 --set time.t_end=0.2", &out), 0) << out;
  const std::string whole = read(dir / "whole" / "capsules.csv");
  EXPECT_EQ(read(dir / "parts" / "capsules.csv"), whole);
  const std::string cfg = read(dir / "whole" / "config.toml");
  EXPECT_NE(cfg.find("orientation = ["), std::string::npos);
  const auto v = volumes(whole);
  ASSERT_EQ(v.size(), 3u);
  // The immersed boundary leaks volume at about 2e-3 per unit time on this coarse
  // grid (h = 0.25 a, 320 elements); 0.2 time units allow 2e-3.
  for (const auto& [capsule, first_last] : v)
    EXPECT_LT(std::abs(first_last.second / first_last.first - 1), 2e-3) << "capsule " << capsule;
  ASSERT_EQ(capsflow("analyze " + (dir / "whole").string() + " --reference-time 0 --window 0.02 0.2 --bootstrap 20", &out), 0)
      << out;
  EXPECT_NE(read(dir / "whole" / "analysis" / "diffusion.csv").find("t,lag,sigma2_x,sigma2_y,sigma2_z"), std::string::npos);
  EXPECT_NE(read(dir / "whole" / "analysis" / "diffusion.json").find("\"D_zz\""), std::string::npos);
  fs::remove_all(dir);
}

// The dilute suspension (examples/suspension_small.toml, 6 cells, h = a/4) past shear-rate time
// 33.75, where it stopped on the 5 % volume guard before the volume correction (the cells lost
// 0.8-4.6 % by 20). Catches: a volume correction that does not hold each cell to 0.1 %, or that
// is off by default; and the run failing without it (else this test would prove nothing).
TEST(SuspensionRun, DiluteCellsKeepTheirVolumes) {
  const fs::path dir = fs::temp_directory_path() / ("capsflow_dilute_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const std::string example = (fs::path(CAPSFLOW_SOURCE_DIR) / "examples" / "suspension_small.toml").string();
  const std::string common = " --threads 1 --no-plots --set time.t_end=40 --set output.every=64";
  std::string out;
  ASSERT_EQ(capsflow("run " + example + common + " --out " + (dir / "on").string(), &out), 0) << out;
  for (const auto& [capsule, first_last] : volumes(read(dir / "on" / "capsules.csv")))
    EXPECT_LT(std::abs(first_last.second / first_last.first - 1), 1e-3) << "capsule " << capsule;
  EXPECT_EQ(capsflow("run " + example + common + " --set correction.volume=false --out " + (dir / "off").string(), &out), 4)
      << out;
  EXPECT_NE(out.find("changed its volume"), std::string::npos) << out;
  fs::remove_all(dir);
}

// The dense stress case (examples/suspension_stress.toml: 18 red cells at 29.5 % in an 8 x 4 x 8
// box) past shear-rate time 8.28, where the contact check with the nearest sample's tangent plane
// as the gap reported an overlap of two cells whose control meshes were 0.38 a apart and stopped
// the run (7.34 without the corrections). Catches: a gap measure that the rim of a coarse cell
// fools again (checked by hand: SurfaceSamples::tangent_gap reverted to the nearest sample's plane
// fails this test at 8.28; to t = 7.5 it did not), a separation or volume correction that breaks
// a dense run.
TEST(SuspensionRun, DenseStressCasePassesItsOldFalseOverlap) {
  const fs::path dir = fs::temp_directory_path() / ("capsflow_stress_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const std::string example = (fs::path(CAPSFLOW_SOURCE_DIR) / "examples" / "suspension_stress.toml").string();
  std::string out;
  ASSERT_EQ(capsflow("run " + example + " --threads 1 --no-plots --set time.t_end=9 --set output.membranes_every=0 --out " +
                         (dir / "on").string(),
                     &out),
            0)
      << out;
  for (const auto& [capsule, first_last] : volumes(read(dir / "on" / "capsules.csv")))
    EXPECT_LT(std::abs(first_last.second / first_last.first - 1), 1e-3) << "capsule " << capsule;
  fs::remove_all(dir);
}
