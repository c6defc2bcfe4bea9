# Included by CTest after the discovered GoogleTest cases (TEST_INCLUDE_FILES, tests/CMakeLists.txt):
# the restart, kill, branch and retry tests (integration, they run the real binary) also carry the label
# `restart`, which the sanitizer preset selects besides `unit` (CMakePresets.json).
set_tests_properties(
  StopAndKill.SigtermCheckpointsAndResumeMatchesAnUninterruptedRun
  StopAndKill.SigintStopsWithCode130
  StopAndKill.KillNineAtAnyMomentLeavesNothingCorrupt
  StopAndKill.BlowUpKeepsTheLastGoodCheckpointAndOutputs
  Cli.ResumeFailsClearly
  Cli.ResumedRunIsBitwiseIdenticalToAnUninterruptedOne
  Cli.ABranchStartsFromAnotherRunsCheckpointWithOtherSettings
  Cli.AnUnstableStepIsTakenAgainInSubSteps
  PROPERTIES LABELS "integration;restart")
