// Inflow zones (solver/inflow.hpp): the inlet's lattice points, the rate from a discharge or a
// series, the buffer's layers, conversion at the polygon and creation at the back with new ids,
// the checkpoint state, and the settings' refusals.
#include "sphworks/core/error.hpp"
#include "sphworks/io/case_file.hpp"
#include "sphworks/io/checkpoint_file.hpp"
#include "sphworks/solver/inflow.hpp"
#include "sphworks/solver/settings.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <set>

using namespace sphworks;
using namespace sphworks::solver;

namespace {

// A 0.1 x 0.06 m inlet at x = 0.1 (normal +x) in a 1 m box, dr = 0.02.
Settings channel(const std::vector<std::string>& sets) {
  std::vector<std::string> all = {
      "lattice.dr=0.02", "domain.min=[0, 0, 0]", "domain.max=[1, 0.12, 0.2]",
      "inflow.in.polygon=\"0.1,0,0; 0.1,0.12,0; 0.1,0.12,0.06; 0.1,0,0.06\""};
  all.insert(all.end(), sets.begin(), sets.end());
  const auto cfg = io::CaseConfig::from_overrides(all, ".");
  return resolve_settings(cfg, Vec3::Zero(), Vec3(1, 1, 1));
}

}  // namespace

TEST(Inflow, LatticePointsRateAndLayers) {
  const Settings s = channel({"inflow.in.discharge=0.0072"});
  const Inflow in(s, Vec3::Zero());
  ASSERT_EQ(in.zones().size(), 1u);
  const InflowZone& z = in.zones()[0];
  EXPECT_EQ(z.points.size(), 18u);  // 6 across, 3 up
  EXPECT_NEAR(z.normal.x(), 1, 1e-15);
  EXPECT_NEAR(z.lattice_area, 18 * 4e-4, 1e-15);
  EXPECT_NEAR(z.polygon_area, 0.0072, 1e-15);
  EXPECT_NEAR(z.velocity, 1.0, 1e-12);  // 0.0072 m^3/s over 18 dr^2
  EXPECT_EQ(z.layers, 3);               // Wendland, alpha 1.5: support 3 dr
  EXPECT_NEAR(z.level, 0.06, 1e-15);    // the polygon's top
  for (const Vec3& p : z.points) {      // on the fluid's lattice (origin + (i + 1/2) dr)
    EXPECT_NEAR(std::fmod(p.y() / 0.02, 1.0), 0.5, 1e-9);
    EXPECT_NEAR(std::fmod(p.z() / 0.02, 1.0), 0.5, 1e-9);
    EXPECT_DOUBLE_EQ(p.x(), 0.1);
  }
}

TEST(Inflow, SeriesIsLinearAndHeld) {
  InflowSpec z;
  z.series = {{{0.0, 1.0}}, {{1.0, 3.0}}};
  EXPECT_DOUBLE_EQ(z.value_at(-1), 1.0);
  EXPECT_DOUBLE_EQ(z.value_at(0.25), 1.5);
  EXPECT_DOUBLE_EQ(z.value_at(2), 3.0);
}

TEST(Inflow, LayersConvertAtThePolygonAndAreCreatedBehind) {
  const Settings s = channel({"inflow.in.velocity=0.5"});
  Inflow in(s, Vec3::Zero());
  SimState st;
  st.meta.next_id = 1000;
  st.c0 = 10;
  in.create_initial(st, nullptr);
  ASSERT_EQ(st.particles.size(), 54u);  // 3 layers of 18
  EXPECT_EQ(st.meta.next_id, 1054u);
  in.settle_initial(st);
  const double dt = 0.004;  // 2 mm a step: one spacing in 10 steps
  std::int64_t entered = 0;
  double mass = 0;
  for (int step = 0; step < 24; ++step) {
    for (std::size_t i = 0; i < st.particles.size(); ++i)  // what a scheme does with a buffer
      if (Inflow::is_buffer(st.particles, i))
        st.particles.position[i] += dt * st.particles.velocity[i];
      else
        st.particles.position[i] += dt * Vec3(0.5, 0, 0);
    double m = 0;
    entered += in.after_step(st, dt, nullptr, m);
    mass += m;
    st.time += dt;
  }
  // 24 steps = 4.8 cm: layers 0 and 1 crossed (at 1 and 3 cm), 2 new layers were created
  // (at 2 and 4 cm).
  EXPECT_EQ(entered, 36);
  EXPECT_EQ(in.zones()[0].entered, 36);
  EXPECT_EQ(in.zones()[0].created, 5);
  EXPECT_EQ(in.created_particles(), 90);
  EXPECT_GT(mass, 36 * 1000 * 8e-6 * 0.999);
  ASSERT_EQ(st.particles.size(), 90u);
  std::set<std::uint64_t> ids(st.particles.id.begin(), st.particles.id.end());
  EXPECT_EQ(ids.size(), 90u);
  EXPECT_EQ(*ids.begin(), 1000u);
  EXPECT_EQ(*ids.rbegin(), 1089u);
  // The buffer is still 3 whole layers behind the polygon, one spacing apart.
  std::size_t buffer = 0;
  for (std::size_t i = 0; i < st.particles.size(); ++i) {
    const double x = st.particles.position[i].x();
    if (Inflow::is_buffer(st.particles, i)) {
      ++buffer;
      EXPECT_LT(x, 0.1);
      EXPECT_GT(x, 0.1 - 3 * 0.02);
      // On the moved lattice: 4.8 cm past the initial nodes (0.1 - (m + 1/2) dr).
      const double m = (0.1 + 0.048 - x) / 0.02 - 0.5;
      EXPECT_NEAR(m, std::round(m), 1e-9);
    } else {
      EXPECT_GE(x, 0.1);
    }
  }
  EXPECT_EQ(buffer, 54u);
  // The state travels through a checkpoint.
  io::CheckpointState c;
  in.save(c);
  Inflow again(s, Vec3::Zero());
  again.load(c, "checkpoint.h5");
  EXPECT_EQ(again.zones()[0].travel, in.zones()[0].travel);
  EXPECT_EQ(again.zones()[0].created, 5);
  EXPECT_THROW(Inflow(channel({"inflow.in.velocity=0.5", "inflow.other.velocity=1",
                               "inflow.other.polygon=\"0.5,0,0; 0.5,0.1,0; 0.5,0.1,0.1\""}),
                      Vec3::Zero())
                   .load(c, "checkpoint.h5"),
               InputError);
}

TEST(Inflow, Refusals) {
  EXPECT_THROW(channel({}), InputError);  // no rate
  EXPECT_THROW(channel({"inflow.in.velocity=1", "inflow.in.discharge=1"}), InputError);
  EXPECT_THROW(channel({"inflow.in.type=\"head\"", "inflow.in.level=0.05"}), InputError);
  EXPECT_THROW(channel({"inflow.in.velocity=1", "outflow.o.point=[1, 0, 0]"}), InputError);
  EXPECT_THROW(channel({"inflow.in.velocity=1", "outflow.o.min=[1, 0, 0]",
                        "outflow.o.max=[0.5, 1, 1]"}),
               InputError);
  const Settings ok = channel({"inflow.in.velocity=1", "outflow.o.point=[0.9, 0, 0]",
                               "outflow.o.normal=[2, 0, 0]"});
  // The case's outflow, after the inlet's own back door (fluid flowing back through it).
  ASSERT_EQ(ok.domain.outflows.size(), 2u);
  const OutflowSpec& back = ok.domain.outflows[0];
  EXPECT_TRUE(back.inlet.has_value());
  EXPECT_TRUE(back.takes(Vec3(0.09, 0.05, 0.03)));   // behind the polygon
  EXPECT_FALSE(back.takes(Vec3(0.11, 0.05, 0.03)));  // in front
  EXPECT_FALSE(back.takes(Vec3(0.09, 0.05, 0.08)));  // behind the plane, above the polygon
  EXPECT_TRUE(ok.domain.outflows[1].takes(Vec3(0.95, 0, 0)));
  EXPECT_FALSE(ok.domain.outflows[1].takes(Vec3(0.85, 0, 0)));
  // A buffer that does not fit in the domain, a polygon without lattice nodes.
  EXPECT_THROW(Inflow(channel({"inflow.in.velocity=1",
                               "inflow.in.polygon=\"0.02,0,0; 0.02,0.12,0; 0.02,0.12,0.06\""}),
                      Vec3::Zero()),
               InputError);
  EXPECT_THROW(Inflow(channel({"inflow.in.velocity=1",
                               "inflow.in.polygon=\"0.1,0,0; 0.1,0.005,0; 0.1,0.005,0.005\""}),
                      Vec3::Zero()),
               InputError);
}
