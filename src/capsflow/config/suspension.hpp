#pragma once
// The [suspension] section: expands into [[capsule]] tables when the
// configuration is built, so that everything downstream (the simulation,
// `capsflow config show`, the run's config.toml, resume) sees an explicit
// list of capsules and never packs again.
#include "capsflow/config/resolved.hpp"

namespace capsflow::config {

// The configuration with the capsules [suspension] asks for: the single
// [[capsule]] table (the template) copied N times, each with the center and
// orientation of a random packing (packing/packer.hpp); suspension.count is
// set to 0 and volume_fraction removed, and a note says what was generated.
// Returned unchanged when suspension.count is 0 and no volume_fraction is
// given. ConfigError when the template is missing or sets center or
// orientation, when wall_gap does not clear the immersed-boundary kernel,
// or when the packing cannot be reached.
ResolvedConfig expand_suspension(const ResolvedConfig& resolved);

}  // namespace capsflow::config
