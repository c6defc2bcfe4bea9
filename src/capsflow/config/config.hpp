#pragma once
// The typed configuration that the simulation reads, built from a validated
// ResolvedConfig after the checks that involve several keys (a capsule must
// fit between the walls, dt must not exceed t_end, ...).
//
// Units (dimensionless, as in the paper): lengths in a (capsule radius),
// time in 1/shear rate, viscosity in units of the outer viscosity.
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "capsflow/config/resolved.hpp"
#include "capsflow/ib/kernels.hpp"
#include "capsflow/membrane/law_table.hpp"

namespace capsflow::config {

enum class Shape { sphere, ellipsoid, biconcave };
enum class MeshBase { icosahedron, octahedron };
enum class Scheme { modified_loop, loop, paper };
using Law = membrane::LawChoice;  // the membrane layer's list of laws (membrane/law_table.hpp)
enum class BendingForceChoice { exact, paper };
enum class LengthScale { volume, area, rim };
enum class ReferenceShape { initial, sphere, oblate };
enum class BendingReference { initial, stress_free, uniform };

template <class E>
struct EnumName {
  const char* name;
  E value;
};
// The config spelling of each enumerator (the schema's choices must match;
// a test checks it).
inline constexpr std::array<EnumName<Shape>, 3> shape_names{
    {{"sphere", Shape::sphere}, {"ellipsoid", Shape::ellipsoid}, {"biconcave", Shape::biconcave}}};
inline constexpr std::array<EnumName<MeshBase>, 2> base_names{
    {{"icosahedron", MeshBase::icosahedron}, {"octahedron", MeshBase::octahedron}}};
inline constexpr std::array<EnumName<Scheme>, 3> scheme_names{
    {{"modified_loop", Scheme::modified_loop}, {"loop", Scheme::loop}, {"paper", Scheme::paper}}};
enum class QuadratureChoice { barycentre, three_point, six_point };
inline constexpr std::array<EnumName<QuadratureChoice>, 3> quadrature_names{
    {{"barycentre", QuadratureChoice::barycentre},
     {"three_point", QuadratureChoice::three_point},
     {"six_point", QuadratureChoice::six_point}}};
// Generated from membrane::law_table, so the config's spelling is the table's.
inline constexpr std::array<EnumName<Law>, membrane::law_table.size()> law_names = [] {
  std::array<EnumName<Law>, membrane::law_table.size()> names{};
  for (std::size_t i = 0; i < names.size(); ++i) names[i] = {membrane::law_table[i].name.data(), membrane::law_table[i].law};
  return names;
}();
inline constexpr std::array<EnumName<BendingForceChoice>, 2> bending_force_names{
    {{"exact", BendingForceChoice::exact}, {"paper", BendingForceChoice::paper}}};
inline constexpr std::array<EnumName<LengthScale>, 3> length_scale_names{
    {{"volume", LengthScale::volume}, {"area", LengthScale::area}, {"rim", LengthScale::rim}}};
inline constexpr std::array<EnumName<ReferenceShape>, 3> reference_shape_names{
    {{"initial", ReferenceShape::initial}, {"sphere", ReferenceShape::sphere}, {"oblate", ReferenceShape::oblate}}};
inline constexpr std::array<EnumName<BendingReference>, 3> bending_reference_names{
    {{"initial", BendingReference::initial}, {"stress_free", BendingReference::stress_free},
     {"uniform", BendingReference::uniform}}};

struct DomainConfig {
  Real3 size;  // Lx, Ly, Lz [a]
};

struct GridConfig {
  Int3 cells;  // Nx, Ny, Nz
};

enum class InitialFlow { laminar, rest, shear };
enum class FftPlanning { estimate, measure };
inline constexpr std::array<EnumName<InitialFlow>, 3> initial_flow_names{
    {{"laminar", InitialFlow::laminar}, {"rest", InitialFlow::rest}, {"shear", InitialFlow::shear}}};

enum class BaseFlowChoice { shear, poiseuille, couette_poiseuille };
enum class DriveChoice { pressure_gradient, flow_rate };
inline constexpr std::array<EnumName<DriveChoice>, 2> drive_names{
    {{"pressure_gradient", DriveChoice::pressure_gradient}, {"flow_rate", DriveChoice::flow_rate}}};
inline constexpr std::array<EnumName<BaseFlowChoice>, 3> base_flow_names{
    {{"shear", BaseFlowChoice::shear},
     {"poiseuille", BaseFlowChoice::poiseuille},
     {"couette_poiseuille", BaseFlowChoice::couette_poiseuille}}};
inline constexpr std::array<EnumName<FftPlanning>, 2> fft_planning_names{
    {{"estimate", FftPlanning::estimate}, {"measure", FftPlanning::measure}}};

enum class FieldRegion { shear_plane, volume };
inline constexpr std::array<EnumName<FieldRegion>, 2> field_region_names{
    {{"shear_plane", FieldRegion::shear_plane}, {"volume", FieldRegion::volume}}};

struct FlowConfig {
  double Re;           // rho * shear rate * a^2 / mu; 0 = Stokes
  InitialFlow initial;  // laminar (shear: its old name) or rest
  BaseFlowChoice base = BaseFlowChoice::shear;
  double wall_speed_bottom = 0, wall_speed_top = 0;  // couette_poiseuille only [shear rate a]
  double pressure_gradient = 0;                      // -dp/dx, couette_poiseuille only [mu shear rate / a]
  DriveChoice drive = DriveChoice::pressure_gradient;  // held fixed: the pressure gradient or the flow rate
  Real3 body_force;    // [mu shear rate / a]
};

enum class ViscousSchemeChoice { automatic, crank_nicolson, backward_euler };
inline constexpr std::array<EnumName<ViscousSchemeChoice>, 3> viscous_scheme_names{
    {{"auto", ViscousSchemeChoice::automatic},
     {"crank_nicolson", ViscousSchemeChoice::crank_nicolson},
     {"backward_euler", ViscousSchemeChoice::backward_euler}}};

// The first GMRES iterate of each variable-viscosity solve: the last step's solution, or zero.
enum class KrylovGuess { previous, zero };
inline constexpr std::array<EnumName<KrylovGuess>, 2> krylov_guess_names{
    {{"previous", KrylovGuess::previous}, {"zero", KrylovGuess::zero}}};

struct SolverConfig {
  FftPlanning fft_planning;
  ViscousSchemeChoice viscous_scheme = ViscousSchemeChoice::automatic;  // Navier-Stokes (Re > 0) only
  double krylov_tolerance = 1e-8;   // GMRES relative preconditioned residual (viscosity_ratio != 1)
  int krylov_max_iterations = 200;  // GMRES iterations per solve
  int krylov_restart = 20;          // GMRES restart length
  KrylovGuess krylov_guess = KrylovGuess::previous;  // GMRES's first iterate
};

enum class InstabilityAction { stop, substep };
inline constexpr std::array<EnumName<InstabilityAction>, 2> instability_action_names{
    {{"stop", InstabilityAction::stop}, {"substep", InstabilityAction::substep}}};

struct TimeConfig {
  double t_end;               // [1/shear rate]
  std::optional<double> dt;   // [1/shear rate]; nullopt = automatic estimate
  double max_volume_change = 0.05;  // relative; 0 = no check
  InstabilityAction on_instability = InstabilityAction::substep;  // sim::Simulation::retry_finer
  int max_substeps = 32;      // a power of two
  double substep_window = 1.0;  // [1/shear rate] at the finer step before the coarser is tried again
};

struct OutputConfig {
  std::int64_t every;            // steps between time-series rows
  std::int64_t membranes_every;  // steps between membrane snapshots; 0 = none
  int membranes_refine = 0;        // 0, 1, 2: refined limit surfaces in the membrane snapshots
  std::int64_t fields_every = 0;  // steps between fluid snapshots; 0 = none
  FieldRegion fields = FieldRegion::shear_plane;
};

struct CheckpointConfig {
  std::int64_t every;  // steps; 0 = not by steps
  double minutes;      // wall-clock minutes; 0 = not by the clock
};

enum class OverlapAction { stop, warn };
inline constexpr std::array<EnumName<OverlapAction>, 2> overlap_action_names{
    {{"stop", OverlapAction::stop}, {"warn", OverlapAction::warn}}};

struct ContactConfig {
  std::int64_t every = 10;                // steps between overlap checks
  double range = 1.0;                     // pairs closer than this are measured [a]
  OverlapAction on_overlap = OverlapAction::stop;
  std::optional<double> min_gap_warning;  // [a]; nullopt = the smallest grid spacing; 0 = never
};

// Short-range repulsion between membranes and from the walls (sim/repulsion.hpp).
struct RepulsionConfig {
  double strength = 30.0;            // traction at zero gap [mu shear rate a]; 0: off
  std::optional<double> range;       // [a]; nullopt = twice the smallest grid spacing
  std::optional<double> wall_range;  // [a]; nullopt = range
};

// Kinematic corrections applied after each step's marker advance (sim/volume_correction.hpp,
// sim/separation.hpp): per-capsule volume conservation and a minimum membrane gap.
struct CorrectionConfig {
  bool volume = true;              // restore each capsule's initial volume every step
  std::optional<double> min_gap;   // [a] between limit surfaces; nullopt = half the smallest grid spacing; 0: off
  std::optional<double> wall_gap;  // [a] of control points from the kernel's wall layer; nullopt = min_gap
  int sweeps = 4;                  // separation sweeps per step
};

// The membrane velocity's correction for the kernel's width (ib/velocity_correction.hpp): none
// (the paper's plain interpolation), smoothing (the O(h^2) smoothing undone), full (and the O(h)
// kink across the membrane).
enum class VelocityCorrectionChoice { none, smoothing, full };
inline constexpr std::array<EnumName<VelocityCorrectionChoice>, 3> velocity_correction_names{
    {{"none", VelocityCorrectionChoice::none},
     {"smoothing", VelocityCorrectionChoice::smoothing},
     {"full", VelocityCorrectionChoice::full}}};

// The immersed-boundary coupling (ib/kernels.hpp).
struct IbConfig {
  ib::Kernel kernel = ib::Kernel::peskin4;
  VelocityCorrectionChoice velocity_correction = VelocityCorrectionChoice::none;
  // The kernel's half-width [grid spacings]: the wall layer no marker may enter is this times h_y.
  double half_width() const { return ib::support_half_width(kernel); }
};

// Mesh-quality warnings of a run (driver/quality_watch.hpp); 0: never.
struct QualityConfig {
  double min_angle_warning = 10.0;      // [deg]
  double max_area_ratio_warning = 1.5;  // [1]
};

struct CapsuleConfig {
  Shape shape;
  std::optional<Real3> axes;  // ellipsoid semi-axes [a]
  MeshBase base;
  int level;
  Scheme scheme;
  QuadratureChoice quadrature = QuadratureChoice::barycentre;  // per element, for forces and geometry
  Law law;
  std::optional<double> area_dilation;  // Skalak C
  std::optional<double> thickness;      // thin shell h [a]
  BendingForceChoice bending_force;
  double G;                // the paper's mu * shear rate * a / (E h)
  double bending;          // the paper's kappa_B / (a^2 E h)
  double viscosity_ratio;  // lambda = mu_in / mu_out
  Real3 center;            // initial centroid [a]
  // Red-cell options (docs/rbc.md).
  LengthScale length_scale = LengthScale::volume;  // what a is for the biconcave cell
  ReferenceShape reference_shape = ReferenceShape::initial;  // stress-free state for in-plane strain
  std::optional<double> reference_aspect;  // oblate reference: short / long semi-axis
  BendingReference bending_reference = BendingReference::initial;  // where kappa_m^R comes from
  std::optional<double> reference_mean_curvature;  // uniform kappa_m^R [1/a], -1/R on a sphere of radius R
  double inclination = 0;  // initial rotation about z through the centroid [rad]
  Real4 orientation{0, 0, 1, 0};  // rotation [axis x, y, z (non-zero), angle rad] applied before the inclination

  // Ca = mu * shear rate * a / G_s = 3 G, because E h = 3 G_s for the
  // paper's thin neo-Hookean shell (docs/method.md §7.2, §7.5).
  double Ca() const { return 3.0 * G; }
  // Bending modulus in units of G_s a^2: kappa_B / (a^2 G_s) = 3 kappa_hat.
  double bending_over_Gs() const { return 3.0 * bending; }
  // The initial rotation of the shape and its reference about the centroid:
  // R = R_z(inclination) R(orientation), R(orientation) the rotation by its angle about its axis
  // (Rodrigues). Row-major.
  std::array<Real3, 3> rotation() const;
};

// What [suspension] asked for; after build() the capsules it generated are in
// Config::capsules and `count` is 0 (config.toml must not pack again).
struct SuspensionConfig {
  std::int64_t count = 0;       // capsules to generate; 0 = none
  std::int64_t seed = 1;
  double min_gap = 0.1;         // [a] between capsules
  double wall_gap = 0.3;        // [a] from a membrane to a wall
  std::int64_t max_sweeps = 20000;
};

struct Config {
  // The smallest grid spacing min_d L_d / N_d [a]: it sets the time-step limits,
  // the viscous scheme and the default contact-warning gap.
  double smallest_spacing() const;

  DomainConfig domain;
  GridConfig grid;
  FlowConfig flow;
  SolverConfig solver;
  IbConfig ib;
  TimeConfig time;
  OutputConfig output;
  CheckpointConfig checkpoint;
  ContactConfig contact;
  RepulsionConfig repulsion;
  CorrectionConfig correction;
  QualityConfig quality;
  SuspensionConfig suspension;
  std::vector<CapsuleConfig> capsules;
  ResolvedConfig resolved;  // what the typed values came from, with origins
};

// Builds the typed config; throws ConfigError listing every cross-key problem.
// A [suspension] with count > 0 (or a volume_fraction) is expanded first
// (config/suspension.hpp): `resolved` of the result lists the generated capsules.
Config build(const ResolvedConfig& resolved);

// Keys read while building (section.key), to prove the builder covers the schema.
std::vector<std::string> keys_read_by_build(const ResolvedConfig& resolved);

const char* to_string(Shape);
const char* to_string(MeshBase);
const char* to_string(Scheme);
const char* to_string(QuadratureChoice);
const char* to_string(Law);
const char* to_string(BendingForceChoice);
const char* to_string(LengthScale);
const char* to_string(ReferenceShape);
const char* to_string(BendingReference);
const char* to_string(VelocityCorrectionChoice);

// "section.key" -> the spellings of the enum it maps to.
std::map<std::string, std::vector<std::string>> enum_choices();

}  // namespace capsflow::config
