#include "capsflow/config/config.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <set>

#include "capsflow/config/start_overlap.hpp"
#include "capsflow/config/suspension.hpp"
#include "capsflow/core/error.hpp"
#include "capsflow/core/rotation.hpp"
#include "capsflow/mesh/shapes.hpp"
#include "capsflow/packing/bodies.hpp"

namespace capsflow::config {

namespace {

// Typed access to a resolved table that remembers which keys were read.
class Reader {
 public:
  Reader(const ResolvedConfig& r, std::set<std::string>* seen) : r_(r), seen_(seen) {}

  template <class T>
  std::optional<T> optional(const std::string& section, const std::string& key, int index = -1) const {
    if (seen_) seen_->insert(section + "." + key);
    const Entry* e = r_.find(section, key, index);
    if (!e) return std::nullopt;
    return std::get<T>(e->value);
  }
  Value raw(const std::string& section, const std::string& key) const {
    if (seen_) seen_->insert(section + "." + key);
    const Entry* e = r_.find(section, key);
    if (!e) throw ConfigError(fmt::format("internal: {}.{} has no value after validation", section, key));
    return e->value;
  }
  template <class T>
  T get(const std::string& section, const std::string& key, int index = -1) const {
    auto v = optional<T>(section, key, index);
    if (!v) throw ConfigError(fmt::format("internal: {}.{} has no value after validation", section, key));
    return *v;
  }

 private:
  const ResolvedConfig& r_;
  std::set<std::string>* seen_;
};

template <class E, std::size_t N>
E parse_enum(const std::string& s, const std::array<EnumName<E>, N>& table) {
  for (const auto& [name, value] : table)
    if (s == name) return value;
  throw ConfigError("internal: unexpected choice " + s);
}

template <class E, std::size_t N>
const char* enum_name(E v, const std::array<EnumName<E>, N>& table) {
  for (const auto& [name, value] : table)
    if (v == value) return name;
  return "?";
}

template <class E, std::size_t N>
std::vector<std::string> enum_names(const std::array<EnumName<E>, N>& table) {
  std::vector<std::string> out;
  for (const auto& entry : table) out.emplace_back(entry.name);
  return out;
}

CapsuleConfig read_capsule(const Reader& rd, int i) {
  CapsuleConfig c{};
  c.shape = parse_enum(rd.get<std::string>("capsule", "shape", i), shape_names);
  c.axes = rd.optional<Real3>("capsule", "axes", i);
  c.base = parse_enum(rd.get<std::string>("capsule", "base", i), base_names);
  c.level = static_cast<int>(rd.get<std::int64_t>("capsule", "level", i));
  c.scheme = parse_enum(rd.get<std::string>("capsule", "scheme", i), scheme_names);
  c.quadrature = parse_enum(rd.get<std::string>("capsule", "quadrature", i), quadrature_names);
  c.law = parse_enum(rd.get<std::string>("capsule", "law", i), law_names);
  c.area_dilation = rd.optional<double>("capsule", "area_dilation", i);
  c.thickness = rd.optional<double>("capsule", "thickness", i);
  c.bending_force = parse_enum(rd.get<std::string>("capsule", "bending_force", i), bending_force_names);
  const auto G = rd.optional<double>("capsule", "G", i);
  const auto Ca = rd.optional<double>("capsule", "Ca", i);
  c.G = G ? *G : *Ca / 3.0;  // validation guarantees exactly one of them
  c.bending = rd.get<double>("capsule", "bending", i);
  c.viscosity_ratio = rd.get<double>("capsule", "viscosity_ratio", i);
  c.center = rd.get<Real3>("capsule", "center", i);
  if (auto ls = rd.optional<std::string>("capsule", "length_scale", i)) c.length_scale = parse_enum(*ls, length_scale_names);
  c.reference_shape = parse_enum(rd.get<std::string>("capsule", "reference_shape", i), reference_shape_names);
  c.reference_aspect = rd.optional<double>("capsule", "reference_aspect", i);
  c.bending_reference = parse_enum(rd.get<std::string>("capsule", "bending_reference", i), bending_reference_names);
  c.reference_mean_curvature = rd.optional<double>("capsule", "reference_mean_curvature", i);
  c.inclination = rd.get<double>("capsule", "inclination", i);
  c.orientation = rd.get<Real4>("capsule", "orientation", i);
  return c;
}

Config read_all(const ResolvedConfig& r, std::set<std::string>* seen) {
  Reader rd(r, seen);
  Config cfg;
  cfg.domain.size = rd.get<Real3>("domain", "size");
  cfg.grid.cells = rd.get<Int3>("grid", "cells");
  cfg.flow.Re = rd.get<double>("flow", "Re");
  cfg.flow.initial = parse_enum(rd.get<std::string>("flow", "initial"), initial_flow_names);
  cfg.flow.base = parse_enum(rd.get<std::string>("flow", "base"), base_flow_names);
  cfg.flow.drive = parse_enum(rd.get<std::string>("flow", "drive"), drive_names);
  if (cfg.flow.base == BaseFlowChoice::couette_poiseuille) {
    cfg.flow.wall_speed_bottom = rd.get<double>("flow", "wall_speed_bottom");
    cfg.flow.wall_speed_top = rd.get<double>("flow", "wall_speed_top");
    cfg.flow.pressure_gradient = rd.get<double>("flow", "pressure_gradient");
  }
  cfg.flow.body_force = rd.get<Real3>("flow", "body_force");
  cfg.solver.fft_planning = parse_enum(rd.get<std::string>("solver", "fft_planning"), fft_planning_names);
  cfg.solver.viscous_scheme = parse_enum(rd.get<std::string>("solver", "viscous_scheme"), viscous_scheme_names);
  cfg.solver.krylov_tolerance = rd.get<double>("solver", "krylov_tolerance");
  cfg.solver.krylov_max_iterations = static_cast<int>(rd.get<std::int64_t>("solver", "krylov_max_iterations"));
  cfg.solver.krylov_restart = static_cast<int>(rd.get<std::int64_t>("solver", "krylov_restart"));
  cfg.solver.krylov_guess = parse_enum(rd.get<std::string>("solver", "krylov_guess"), krylov_guess_names);
  cfg.time.t_end = rd.get<double>("time", "t_end");
  if (auto dt = rd.raw("time", "dt"); std::holds_alternative<double>(dt)) cfg.time.dt = std::get<double>(dt);
  cfg.time.max_volume_change = rd.get<double>("time", "max_volume_change");
  cfg.time.on_instability = parse_enum(rd.get<std::string>("time", "on_instability"), instability_action_names);
  cfg.time.max_substeps = static_cast<int>(rd.get<std::int64_t>("time", "max_substeps"));
  cfg.time.substep_window = rd.get<double>("time", "substep_window");
  cfg.output.every = rd.get<std::int64_t>("output", "every");
  cfg.output.membranes_every = rd.get<std::int64_t>("output", "membranes_every");
  cfg.output.membranes_refine = static_cast<int>(rd.get<std::int64_t>("output", "membranes_refine"));
  cfg.output.fields_every = rd.get<std::int64_t>("output", "fields_every");
  cfg.output.fields = parse_enum(rd.get<std::string>("output", "fields"), field_region_names);
  cfg.checkpoint.every = rd.get<std::int64_t>("checkpoint", "every");
  cfg.checkpoint.minutes = rd.get<double>("checkpoint", "minutes");
  cfg.contact.every = rd.get<std::int64_t>("contact", "every");
  cfg.contact.range = rd.get<double>("contact", "range");
  cfg.contact.on_overlap = parse_enum(rd.get<std::string>("contact", "on_overlap"), overlap_action_names);
  if (auto g = rd.raw("contact", "min_gap_warning"); std::holds_alternative<double>(g)) cfg.contact.min_gap_warning = std::get<double>(g);
  cfg.repulsion.strength = rd.get<double>("repulsion", "strength");
  if (auto v = rd.raw("repulsion", "range"); std::holds_alternative<double>(v)) cfg.repulsion.range = std::get<double>(v);
  if (auto v = rd.raw("repulsion", "wall_range"); std::holds_alternative<double>(v)) cfg.repulsion.wall_range = std::get<double>(v);
  cfg.correction.volume = rd.get<bool>("correction", "volume");
  if (auto v = rd.raw("correction", "min_gap"); std::holds_alternative<double>(v)) cfg.correction.min_gap = std::get<double>(v);
  if (auto v = rd.raw("correction", "wall_gap"); std::holds_alternative<double>(v)) cfg.correction.wall_gap = std::get<double>(v);
  cfg.correction.sweeps = static_cast<int>(rd.get<std::int64_t>("correction", "sweeps"));
  // One of the table's names (the schema's choices come from it).
  cfg.ib.kernel = ib::kernel_named(rd.get<std::string>("ib", "kernel")).value_or(ib::Kernel::peskin4);
  cfg.ib.velocity_correction = parse_enum(rd.get<std::string>("ib", "velocity_correction"), velocity_correction_names);
  cfg.quality.min_angle_warning = rd.get<double>("quality", "min_angle_warning");
  cfg.quality.max_area_ratio_warning = rd.get<double>("quality", "max_area_ratio_warning");
  cfg.suspension.count = rd.get<std::int64_t>("suspension", "count");
  (void)rd.optional<double>("suspension", "volume_fraction");  // used by expand_suspension only
  cfg.suspension.seed = rd.get<std::int64_t>("suspension", "seed");
  cfg.suspension.min_gap = rd.get<double>("suspension", "min_gap");
  cfg.suspension.wall_gap = rd.get<double>("suspension", "wall_gap");
  cfg.suspension.max_sweeps = rd.get<std::int64_t>("suspension", "max_sweeps");
  auto it = r.arrays.find("capsule");
  const int n = it == r.arrays.end() ? 0 : static_cast<int>(it->second.size());
  for (int i = 0; i < n; ++i) cfg.capsules.push_back(read_capsule(rd, i));
  cfg.resolved = r;
  return cfg;
}

// Half-extent of the membrane along y about its centroid: the support
// function of the exact shape (packing/bodies.hpp) in the direction of y seen
// from the body frame, for the rotated shape too. The biconcave body of the
// packing has its symmetry axis along z, the capsule's along y (sim/capsule.cpp
// turns (x, y, z) -> (x, z, -y)), hence the extra turn A^T.
double half_height(const CapsuleConfig& c) {
  if (c.orientation[0] == 0 && c.orientation[1] == 0 && c.orientation[2] == 0) return 0;  // reported by check_cross_keys
  const auto R = c.rotation();
  const Vec3 y_in_body{R[1][0], R[1][1], R[1][2]};  // R^T e_y
  switch (c.shape) {
    case Shape::sphere: return 1.0;
    case Shape::ellipsoid:
      return c.axes ? packing::ellipsoid_shape({(*c.axes)[0], (*c.axes)[1], (*c.axes)[2]}).support(y_in_body) : 0.0;
    case Shape::biconcave: {
      const Vec3 in_packing_body{y_in_body.x, -y_in_body.z, y_in_body.y};  // A^T (x, y, z) = (x, -z, y)
      return packing::evans_fung_shape(mesh::evans_fung_unit_volume_rim_radius).support(in_packing_body);
    }
  }
  return 0;
}

void check_cross_keys(const Config& cfg) {
  std::vector<std::string> problems;
  const auto origin = [&](const std::string& s, const std::string& k, int i = -1) {
    const Entry* e = cfg.resolved.find(s, k, i);
    return e ? e->origin : cfg.resolved.source;
  };
  if (cfg.time.dt && *cfg.time.dt > cfg.time.t_end)
    problems.push_back(fmt::format("{}: time.dt = {} exceeds time.t_end = {}", origin("time", "dt"),
                                   format_real(*cfg.time.dt), format_real(cfg.time.t_end)));
  // Only the fluid-only solver applies a body force; a run with capsules would drop it without a word.
  if (const auto& b = cfg.flow.body_force; !cfg.capsules.empty() && (b[0] != 0 || b[1] != 0 || b[2] != 0))
    problems.push_back(fmt::format("{}: flow.body_force = [{}, {}, {}] is applied only to runs without capsules; with "
                                   "capsules it would not act on them: remove it (capsules in a pressure-driven "
                                   "channel: flow.base = \"poiseuille\", or \"couette_poiseuille\" with "
                                   "flow.pressure_gradient)",
                                   origin("flow", "body_force"), format_real(b[0]), format_real(b[1]), format_real(b[2])));
  if (cfg.flow.drive == DriveChoice::flow_rate) {
    if (cfg.flow.base == BaseFlowChoice::shear)
      problems.push_back(fmt::format("{}: flow.drive = \"flow_rate\" holds a channel's laminar flow rate; with "
                                     "flow.base = \"shear\" there is no pressure-driven flow to hold: use "
                                     "flow.base = \"poiseuille\" or \"couette_poiseuille\"",
                                     origin("flow", "drive")));
    for (std::size_t i = 0; i < cfg.capsules.size(); ++i)
      if (cfg.capsules[i].viscosity_ratio != 1.0) {
        problems.push_back(fmt::format("{}: flow.drive = \"flow_rate\" needs viscosity_ratio = 1 (capsule[{}] has {}): "
                                       "with another viscosity inside, holding the flow rate exactly would take a "
                                       "second Krylov solve per step, which is not built",
                                       origin("flow", "drive"), i, format_real(cfg.capsules[i].viscosity_ratio)));
        break;
      }
  }
  if (cfg.flow.initial == InitialFlow::shear && cfg.flow.base != BaseFlowChoice::shear)
    problems.push_back(fmt::format("{}: flow.initial = \"shear\" is the old name of \"laminar\" and is kept for "
                                   "flow.base = \"shear\" only; with flow.base = \"{}\" write flow.initial = \"laminar\" "
                                   "(the base flow's steady profile) or \"rest\"",
                                   origin("flow", "initial"), enum_name(cfg.flow.base, base_flow_names)));
  if (const int m = cfg.time.max_substeps; (m & (m - 1)) != 0)
    problems.push_back(fmt::format("{}: time.max_substeps = {} must be a power of two (1, 2, 4, 8, ...): the sub-steps "
                                   "double at each retry",
                                   origin("time", "max_substeps"), m));
  const double half_ly = 0.5 * cfg.domain.size[1];
  for (std::size_t i = 0; i < cfg.capsules.size(); ++i) {
    const auto& c = cfg.capsules[i];
    if (c.orientation[0] == 0 && c.orientation[1] == 0 && c.orientation[2] == 0)
      problems.push_back(fmt::format("{}: capsule[{}].orientation: the rotation axis (its first three numbers) must not be zero",
                                     origin("capsule", "orientation", static_cast<int>(i)), i));
    const double y = c.center[1];
    const double r = half_height(c);
    if (std::abs(y) + r >= half_ly)
      problems.push_back(fmt::format(
          "{}: capsule[{}].center y = {} puts the capsule (half-height {} along y) through a wall; "
          "walls are at y = +-{} (domain.size[1] / 2)",
          origin("capsule", "center", static_cast<int>(i)), i, format_real(y), format_real(r), format_real(half_ly)));
  }
  for (const auto& o : start_overlaps(cfg))
    problems.push_back(fmt::format("{}: {}", origin("capsule", "center", static_cast<int>(o.b)), o.what));
  if (problems.empty()) return;
  std::string msg = fmt::format("{} problem{} in {}:", problems.size(), problems.size() == 1 ? "" : "s",
                                cfg.resolved.source);
  for (const auto& p : problems) msg += "\n  " + p;
  throw ConfigError(msg);
}

}  // namespace

double Config::smallest_spacing() const {
  double h = domain.size[0] / static_cast<double>(grid.cells[0]);
  for (int d = 1; d < 3; ++d) h = std::min(h, domain.size[d] / static_cast<double>(grid.cells[d]));
  return h;
}

std::array<Real3, 3> CapsuleConfig::rotation() const {
  const Vec3 axis{orientation[0], orientation[1], orientation[2]};
  const bool turned = orientation[3] != 0.0 && norm(axis) > 0;  // a zero axis is refused by check_cross_keys
  const Mat3 Ro = turned ? rotation_from_axis_angle(axis, orientation[3]) : Mat3::identity();
  const Mat3 R = rotation_from_axis_angle({0, 0, 1}, inclination) * Ro;
  std::array<Real3, 3> out{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out[i][j] = R.m[i][j];
  return out;
}

Config build(const ResolvedConfig& resolved) {
  Config cfg = read_all(expand_suspension(resolved), nullptr);
  check_cross_keys(cfg);
  return cfg;
}

std::vector<std::string> keys_read_by_build(const ResolvedConfig& resolved) {
  std::set<std::string> seen;
  read_all(resolved, &seen);
  return {seen.begin(), seen.end()};
}

const char* to_string(Shape v) { return enum_name(v, shape_names); }
const char* to_string(MeshBase v) { return enum_name(v, base_names); }
const char* to_string(Scheme v) { return enum_name(v, scheme_names); }
const char* to_string(QuadratureChoice v) { return enum_name(v, quadrature_names); }
const char* to_string(Law v) { return enum_name(v, law_names); }
const char* to_string(BendingForceChoice v) { return enum_name(v, bending_force_names); }
const char* to_string(LengthScale v) { return enum_name(v, length_scale_names); }
const char* to_string(ReferenceShape v) { return enum_name(v, reference_shape_names); }
const char* to_string(BendingReference v) { return enum_name(v, bending_reference_names); }
const char* to_string(VelocityCorrectionChoice v) { return enum_name(v, velocity_correction_names); }

std::map<std::string, std::vector<std::string>> enum_choices() {
  return {{"capsule.shape", enum_names(shape_names)},
          {"capsule.base", enum_names(base_names)},
          {"capsule.scheme", enum_names(scheme_names)},
          {"capsule.quadrature", enum_names(quadrature_names)},
          {"capsule.law", enum_names(law_names)},
          {"capsule.bending_force", enum_names(bending_force_names)},
          {"capsule.length_scale", enum_names(length_scale_names)},
          {"capsule.reference_shape", enum_names(reference_shape_names)},
          {"capsule.bending_reference", enum_names(bending_reference_names)},
          {"flow.initial", enum_names(initial_flow_names)},
          {"contact.on_overlap", enum_names(overlap_action_names)},
          {"time.on_instability", enum_names(instability_action_names)},
          {"solver.fft_planning", enum_names(fft_planning_names)},
          {"solver.viscous_scheme", enum_names(viscous_scheme_names)},
          {"solver.krylov_guess", enum_names(krylov_guess_names)},
          {"ib.velocity_correction", enum_names(velocity_correction_names)},
          {"output.fields", enum_names(field_region_names)}};
}

}  // namespace capsflow::config
