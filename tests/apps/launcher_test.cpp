// capsflow::app::ranks_from_launcher: the rank count read from the launcher's environment before
// MPI starts (apps/capsflow/launcher.hpp).
#include "launcher.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

namespace {

constexpr const char* kLauncherVariables[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "SLURM_STEP_NUM_TASKS"};

// Clears the launchers' variables for one test and puts back what the environment had.
class LauncherEnvironment : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* n : kLauncherVariables) {
      if (const char* v = std::getenv(n)) kept_.emplace_back(n, v);
      unsetenv(n);
    }
  }
  void TearDown() override {
    for (const char* n : kLauncherVariables) unsetenv(n);
    for (const auto& [n, v] : kept_) setenv(n.c_str(), v.c_str(), 1);
  }

 private:
  std::vector<std::pair<std::string, std::string>> kept_;
};

}  // namespace

// mpirun of OpenMPI, PMI_SIZE (MPICH, srun with PMI-2) and SLURM_STEP_NUM_TASKS (srun with PMIx,
// which sets no size of its own), in that order. Catches an srun launch that would run P copies of
// a plain run instead of one run on P ranks, and a variable that is not a count taken as one.
TEST_F(LauncherEnvironment, RanksFromEachLaunchersVariable) {
  using capsflow::app::ranks_from_launcher;
  EXPECT_EQ(ranks_from_launcher(), 1);
  setenv("SLURM_STEP_NUM_TASKS", "4", 1);
  EXPECT_EQ(ranks_from_launcher(), 4);
  setenv("PMI_SIZE", "3", 1);
  EXPECT_EQ(ranks_from_launcher(), 3);
  setenv("OMPI_COMM_WORLD_SIZE", "2", 1);
  EXPECT_EQ(ranks_from_launcher(), 2);
  setenv("OMPI_COMM_WORLD_SIZE", "two", 1);  // not a count: the next variable decides
  EXPECT_EQ(ranks_from_launcher(), 3);
  setenv("PMI_SIZE", "1", 1);
  setenv("SLURM_STEP_NUM_TASKS", "1", 1);
  EXPECT_EQ(ranks_from_launcher(), 1);
}
