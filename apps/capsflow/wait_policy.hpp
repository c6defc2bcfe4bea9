#pragma once
// How OpenMP threads wait at the end of a parallel region.
//
// libgomp's default (OMP_WAIT_POLICY unset) lets an idle thread spin for about
// 300 000 iterations before it sleeps. On a machine where another process holds
// one of the cores, the spinning thread takes the time slice the descheduled
// worker needs, and every barrier of the step waits a slice: measured on the
// 2-core machine with one core busy, examples/suspension_rbc30.toml ran at
// 2.37 steps/s on 2 threads against 3.44 on 1 thread; with the passive policy
// at 4.16 (docs/performance.md, "Threads beside a busy core"). On an idle
// machine spinning is faster, by up to 1.4x on this VM when its wake-ups are
// slow (65-160 us a region), which is why the step opens few regions
// (docs/performance.md, "One region per solve").
//
// libgomp reads the variable once, when it is loaded, before main() runs. So
// capsflow, when the user has chosen nothing, sets OMP_WAIT_POLICY=passive and
// executes itself again (same process, same pid, same arguments). A user who
// sets OMP_WAIT_POLICY or GOMP_SPINCOUNT keeps that choice.
#include <string>

namespace capsflow::app {

// Call first in main(): returns only when the wait policy is the user's or has
// been set (after the re-execution), or when re-executing is not possible.
void wait_passively_unless_told(char** argv);

// The policy in effect and who chose it, for the log and `capsflow info`, e.g.
// "passive (set by capsflow; OMP_WAIT_POLICY chooses)".
std::string wait_policy_in_effect();

}  // namespace capsflow::app
