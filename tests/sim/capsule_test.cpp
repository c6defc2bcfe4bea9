// Catches: wrong parameter conversion into the membrane (G, Ca, kappa_hat),
// a biconcave cell whose volume is not that of the unit sphere (the length
// scale a), a capsule placed off its centre, and an unrefined mesh handed to
// the modified rules.
#include "capsflow/sim/capsule.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "capsflow/config/loader.hpp"
#include "capsflow/subdivision/limit_evaluation.hpp"
#include "capsflow/subdivision/surface_geometry.hpp"

using namespace capsflow;

namespace {
config::CapsuleConfig capsule(const std::vector<std::string>& o) { return config::build(config::builtin_default(o)).capsules[0]; }
}  // namespace

TEST(Capsule, MembraneParametersFromThePapersGroups) {
  const auto m = sim::membrane_model(capsule({"capsule[0].Ca=0.6", "capsule[0].bending=0.02"}));
  EXPECT_NEAR(std::get<membrane::NeoHookean>(m.law).Gs, 1 / 0.6, 1e-15);
  EXPECT_NEAR(m.bending.kappa_B, 0.02 / 0.2, 1e-15);
  const auto sk = sim::membrane_model(capsule({"capsule[0].law=skalak", "capsule[0].area_dilation=50"}));
  EXPECT_EQ(std::get<membrane::Skalak>(sk.law).C, 50.0);
  EXPECT_TRUE(sim::membrane_model(capsule({"capsule[0].law=shell", "capsule[0].thickness=0.05"})).shell.has_value());
}

TEST(Capsule, BiconcaveCellHasTheVolumeOfTheUnitSphere) {
  const auto cap = sim::make_capsule(capsule({"capsule[0].shape=biconcave", "capsule[0].level=5", "capsule[0].center=[1.0, 2.0, 3.0]"}));
  std::vector<subdivision::SurfaceJet> jets;
  cap.stencils->evaluate(cap.x, jets);
  const auto I = subdivision::integrate(*cap.stencils, jets);
  EXPECT_NEAR(I.volume / (4.0 / 3.0 * std::numbers::pi), 1.0, 2e-3);  // limit surface slightly inside
  EXPECT_LT(norm(I.centroid - Vec3{1, 2, 3}), 1e-10);
  EXPECT_NEAR(I.reduced_volume, 0.6444, 1e-3);
}

TEST(Capsule, OctahedralBaseIsSeparatedForTheModifiedRules) {
  const auto cap = sim::make_capsule(capsule({"capsule[0].base=octahedron", "capsule[0].level=0"}));
  EXPECT_EQ(cap.mesh.faces.size(), 32u) << "octahedron refined once: its vertices were all adjacent EVs";
  const auto loop = sim::make_capsule(capsule({"capsule[0].base=octahedron", "capsule[0].level=0", "capsule[0].scheme=loop"}));
  EXPECT_EQ(loop.mesh.faces.size(), 8u);
}

// One stencil table per connectivity, scheme and quadrature: capsules that share all three share
// it (74 identical cells build one); any difference builds its own; and the shared table gives
// the capsule what its own would (it depends on nothing else).
TEST(Capsule, CapsulesOfOneConnectivityShareTheirStencilTable) {
  std::vector<sim::Capsule> built;
  built.push_back(sim::make_capsule(capsule({"capsule[0].shape=biconcave", "capsule[0].level=2"})));
  const auto moved = capsule({"capsule[0].shape=biconcave", "capsule[0].level=2", "capsule[0].center=[1.0, 0.5, -2.0]",
                              "capsule[0].orientation=[0.0, 1.0, 0.0, 0.7]"});
  const auto shared = sim::make_capsule(moved, built);
  EXPECT_EQ(shared.stencils, built[0].stencils);
  const auto own = sim::make_capsule(moved);
  EXPECT_NE(own.stencils, built[0].stencils);
  EXPECT_EQ(own.stencils->vertices(), shared.stencils->vertices());
  EXPECT_EQ(own.stencils->weights(), shared.stencils->weights());
  EXPECT_EQ(own.reference, shared.reference);
  for (const auto& other : {std::vector<std::string>{"capsule[0].shape=biconcave", "capsule[0].level=1"},
                            {"capsule[0].shape=biconcave", "capsule[0].level=2", "capsule[0].scheme=loop"},
                            {"capsule[0].shape=biconcave", "capsule[0].level=2", "capsule[0].quadrature=three_point"}})
    EXPECT_NE(sim::make_capsule(capsule(other), built).stencils, built[0].stencils) << other.back();
}
