// Settings from a case file: presets fill what the case leaves at the table default, the case
// wins where it sets a key, and contradictions are refused with the key named.
#include "sphworks/core/error.hpp"
#include "sphworks/io/case_file.hpp"
#include "sphworks/solver/settings.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace sphworks;
using namespace sphworks::solver;

namespace {

Settings from(const std::vector<std::string>& sets) {
  std::vector<std::string> all = {"lattice.dr=0.01"};
  all.insert(all.end(), sets.begin(), sets.end());
  const auto cfg = io::CaseConfig::from_overrides(all, ".");
  return resolve_settings(cfg, Vec3::Zero(), Vec3(1, 1, 1));
}

}  // namespace

TEST(SolverSettings, PresetsFillTheirKeys) {
  const Settings seed = from({"solver.preset=\"seed\""});
  EXPECT_EQ(seed.physics.kernel, sph::KernelName::Quartic);
  EXPECT_EQ(seed.physics.alpha, 1.5);
  EXPECT_EQ(seed.physics.c0, 60);
  EXPECT_EQ(seed.physics.laminar_factor, 16);
  EXPECT_EQ(seed.physics.diffusion, Diffusion::None);
  EXPECT_EQ(seed.physics.boundary, Boundary::Dynamic);

  const Settings rec = from({});
  EXPECT_EQ(rec.physics.preset, "recommended");
  EXPECT_EQ(rec.physics.kernel, sph::KernelName::Wendland);
  EXPECT_EQ(rec.physics.diffusion, Diffusion::Fourtakas);
  EXPECT_TRUE(rec.physics.shifting);
  EXPECT_EQ(rec.physics.laminar_factor, 20);
  EXPECT_EQ(rec.physics.boundary, Boundary::Adami);

  const Settings dsph = from({"solver.preset=\"dualsphysics\""});
  EXPECT_EQ(dsph.physics.kernel, sph::KernelName::Cubic);
  EXPECT_NEAR(dsph.physics.alpha, std::sqrt(3.0), 1e-15);
  EXPECT_EQ(dsph.physics.artificial_viscosity, 0.1);
  EXPECT_EQ(dsph.physics.laminar_factor, 0);
  EXPECT_EQ(dsph.physics.sound_speed_factor, 20);
  EXPECT_EQ(dsph.physics.delta, 0.1);
  EXPECT_EQ(dsph.time.scheme, TimeScheme::Verlet);
  EXPECT_EQ(dsph.time.verlet_euler_every, 40);
  EXPECT_EQ(dsph.time.cfl, 0.5);
  EXPECT_EQ(rec.time.scheme, TimeScheme::Symplectic);

  const Settings none = from({"solver.preset=\"none\""});
  EXPECT_EQ(none.physics.diffusion, Diffusion::None);
  EXPECT_FALSE(none.physics.shifting);
  EXPECT_EQ(none.physics.boundary, Boundary::Dynamic);
}

TEST(SolverSettings, TheCaseWinsOverThePreset) {
  const Settings s = from({"solver.preset=\"seed\"", "solver.kernel=\"wendland\"", "solver.c0=30"});
  EXPECT_EQ(s.physics.kernel, sph::KernelName::Wendland);
  EXPECT_EQ(s.physics.c0, 30);
  EXPECT_EQ(s.physics.laminar_factor, 16);  // still the preset's
  EXPECT_EQ(preset_value("seed", "solver.c0"), "60");
  EXPECT_EQ(preset_value("seed", "solver.t_end"), "");
}

TEST(SolverSettings, FacesProbesAndRefusals) {
  const Settings s = from({"domain.periodic=[\"x\"]", "domain.open_faces=[\"+z\"]",
                           "domain.stop_faces=[\"-y\"]", "probes.P.type=\"pressure\"",
                           "probes.P.position=[0.5, 0.5, 0.1]", "probes.P.normal=[0, 0, 2]",
                           "probes.H.type=\"height\"", "probes.H.position=[0.5, 0.5, 0]"});
  EXPECT_EQ(s.domain.faces[0], FacePolicy::Periodic);
  EXPECT_EQ(s.domain.faces[1], FacePolicy::Periodic);
  EXPECT_EQ(s.domain.faces[2], FacePolicy::Stop);
  EXPECT_EQ(s.domain.faces[3], FacePolicy::Wall);
  EXPECT_EQ(s.domain.faces[5], FacePolicy::Open);
  ASSERT_EQ(s.probes.size(), 2u);
  EXPECT_EQ(s.probes[0].normal, Vec3(0, 0, 1));
  EXPECT_DOUBLE_EQ(s.probes[0].offset, 0.01);  // 1 dr by default
  EXPECT_EQ(s.probes[1].z_max, 1.0);           // the domain's top

  EXPECT_THROW(from({"domain.periodic=[\"x\"]", "domain.open_faces=[\"-x\"]"}), InputError);
  EXPECT_THROW(from({"domain.periodic=[\"y\"]", "domain.max=[1, 1.005, 1]"}), InputError);
  EXPECT_THROW(from({"probes.P.type=\"pressure\"", "probes.P.position=[0, 0, 0]"}), InputError);
  try {
    from({"probes.P.type=\"pressure\"", "probes.P.position=[0, 0, 0]"});
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("probes.P"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("normal"), std::string::npos) << e.what();
  }
}

TEST(SolverSettings, FreeSlipAndTheCentripetalTermAreForAdamiWalls) {
  EXPECT_FALSE(from({}).physics.free_slip);
  EXPECT_TRUE(from({"solver.wall_slip=\"free-slip\""}).physics.free_slip);
  for (const auto& sets : std::vector<std::vector<std::string>>{
           {"solver.wall_slip=\"free-slip\"", "solver.boundary=\"dynamic\""},
           {"solver.wall_slip=\"free-slip\"", "solver.preset=\"seed\""},
           {"solver.wall_slip=\"free-slip\"", "solver.scheme=\"isph\""}}) {
    try {
      from(sets);
      ADD_FAILURE() << "free slip accepted with " << sets[1];
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("solver.wall_slip"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(from({"solver.wall_slip=\"slippery\""}), InputError);
  EXPECT_TRUE(from({"solver.wall_centripetal=true"}).physics.wall_centripetal);
  try {
    from({"solver.wall_centripetal=true", "solver.boundary=\"dynamic\""});
    ADD_FAILURE() << "the centripetal term accepted with dynamic walls";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("solver.wall_centripetal"), std::string::npos) << e.what();
  }
}

TEST(SolverSettings, LaminarLatticeRatio) {
  // Independent of dr (a ratio); 20 % lower with the paper's 16; the kernel's lattice error at
  // the recommended alpha is a few per cent and shrinks with a larger support. Reference values:
  // an independent Python lattice sum of the same formula.
  const double w15 = laminar_lattice_ratio(sph::KernelName::Wendland, 1.5, 20);
  const double w20 = laminar_lattice_ratio(sph::KernelName::Wendland, 2.0, 20);
  EXPECT_NEAR(w15, 0.925, 0.002);
  EXPECT_NEAR(w20, 0.9714, 0.002);
  EXPECT_NEAR(laminar_lattice_ratio(sph::KernelName::Quartic, 1.5, 20), 0.9678, 0.002);
  EXPECT_NEAR(laminar_lattice_ratio(sph::KernelName::Wendland, 1.5, 16), 0.8 * w15, 1e-12);
  const double w30 = laminar_lattice_ratio(sph::KernelName::Wendland, 3.0, 20);
  EXPECT_GT(w30, w20);
  EXPECT_NEAR(w30, 0.9865, 0.002);  // the eta^2 = 0.01 h^2 of the denominator keeps it below 1
}

// A georeferenced case gives its points in projected metres; the particle files hold them
// relative to the DEM's local origin, and the solver moves every point of the case there.
TEST(SolverSettings, CasePointsMoveIntoTheParticlesFrame) {
  const Vec3 frame(912000, 6385000, 0);
  const auto cfg = io::CaseConfig::from_overrides(
      {"lattice.dr=0.5", "domain.min=[911966,6385000,476]", "domain.max=[912048,6385040,502]",
       "probes.h.type=height", "probes.h.position=[911979.8,6385020,491.1]",
       "inflow.r.type=head",
       "inflow.r.polygon=\"911973.8,6385017,491.1; 911973.8,6385023,491.1; "
       "911973.8,6385023,496.6\"",
       "inflow.r.level=496.6", "inflow.r.level_probe=[911977.8,6385020,491.1]",
       "outflow.end.point=[912040,6385000,0]", "outflow.end.normal=[1,0,0]",
       "outflow.box.min=[912000,6385000,470]", "outflow.box.max=[912010,6385010,480]"},
      ".");
  const Settings s = resolve_settings(cfg, Vec3::Zero(), Vec3(1, 1, 1), frame);
  EXPECT_NEAR((s.domain.min - Vec3(-34, 0, 476)).norm(), 0, 1e-9);
  EXPECT_NEAR((s.domain.max - Vec3(48, 40, 502)).norm(), 0, 1e-9);
  ASSERT_EQ(s.probes.size(), 1u);
  EXPECT_NEAR((s.probes[0].position - Vec3(-20.2, 20, 491.1)).norm(), 0, 1e-6);
  ASSERT_EQ(s.inflows.size(), 1u);
  EXPECT_NEAR((s.inflows[0].polygon[0] - Vec3(-26.2, 17, 491.1)).norm(), 0, 1e-6);
  EXPECT_NEAR(s.inflows[0].level, 496.6, 1e-12);  // the frame has no height: levels stay
  EXPECT_NEAR((s.inflows[0].level_probe - Vec3(-22.2, 20, 491.1)).norm(), 0, 1e-6);
  bool plane = false, box = false, back = false;
  for (const auto& o : s.domain.outflows) {
    if (o.inlet) {
      back = true;
      EXPECT_NEAR(o.inlet->signed_distance(Vec3(-26.2, 20, 492)), 0, 1e-6);
    } else if (o.box) {
      box = true;
      EXPECT_NEAR((o.min - Vec3(0, 0, 470)).norm(), 0, 1e-9);
    } else {
      plane = true;
      EXPECT_NEAR((o.point - Vec3(40, 0, 0)).norm(), 0, 1e-9);
    }
  }
  EXPECT_TRUE(plane && box && back);
}

TEST(SolverSettings, IsphOptionsAndTheirRefusals) {
  const Settings off = from({"solver.scheme=\"isph\""});
  EXPECT_EQ(off.isph.smagorinsky_cs, 0);  // the recommended preset has no eddy viscosity
  EXPECT_FALSE(off.isph.surface_air);
  const Settings on = from({"solver.scheme=\"isph\"", "solver.turbulence=\"smagorinsky\"",
                            "solver.ppe_surface=\"air\""});
  EXPECT_EQ(on.isph.smagorinsky_cs, 0.12);  // the table default
  EXPECT_TRUE(on.isph.surface_air);
  EXPECT_EQ(from({"solver.scheme=\"isph\"", "solver.turbulence=\"smagorinsky\"",
                  "solver.smagorinsky_cs=0.2"})
                .isph.smagorinsky_cs,
            0.2);
  // The eddy viscosity is an ISPH option; air needs Marrone's normals.
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"solver.turbulence=\"smagorinsky\""},
        std::vector<std::string>{"solver.scheme=\"isph\"", "solver.ppe_surface=\"air\"",
                                 "solver.free_surface=\"divergence\""}}) {
    try {
      from(bad);
      ADD_FAILURE() << "accepted " << bad.front();
    } catch (const InputError& e) {
      const std::string key = bad.size() == 1 ? "solver.turbulence" : "solver.ppe_surface";
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

TEST(SolverSettings, PressureFloorIsAWcsphOptionAtOrBelowZero) {
  EXPECT_FALSE(std::isfinite(from({}).physics.pressure_floor));  // absent: none
  EXPECT_EQ(from({"solver.pressure_floor=-1e5"}).physics.pressure_floor, -1e5);
  EXPECT_THROW(from({"solver.pressure_floor=1000"}), InputError);
  try {
    from({"solver.pressure_floor=-1e5", "solver.scheme=\"isph\""});
    ADD_FAILURE() << "the pressure floor accepted with ISPH";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("solver.pressure_floor"), std::string::npos) << e.what();
  }
}
