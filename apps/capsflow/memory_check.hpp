#pragma once
// Whether a case fits in memory, decided before anything is allocated: a grid
// of 4096^3 cells would otherwise end in std::bad_alloc deep in the set-up.
// The estimate is a lower bound (the fluid arrays per cell, measured), so a
// case that is refused could never have run here.
#include <optional>
#include <string>

#include "capsflow/config/config.hpp"

namespace capsflow::app {

// Bytes the fluid arrays of the case need at least.
double memory_needed(const config::Config& cfg);

// Bytes this process may still allocate: MemAvailable of /proc/meminfo, or
// the cgroup's memory.max when that is smaller; nullopt if neither reads.
std::optional<double> memory_available();

// ConfigError naming grid.cells, the need and what is available, when the
// case cannot fit. `share`: the part of the fluid this machine holds (its
// MPI ranks over all ranks; 1 without MPI).
void check_memory(const config::Config& cfg, double share = 1.0);

// "1.5 GB", "22 TB".
std::string format_bytes(double bytes);

}  // namespace capsflow::app
