// contact.spread: kernel (contact_spread.cpp): the penalty force shared out over the layers
// whose kernel the die cuts. Checked on an elastic block pressed between two flat dies,
// against the property that motivates it (a uniform stress is in equilibrium at the die, so
// the layer on the die carries the stress of the layers above it), and for what the sharing
// must keep (the total force, and so the reactions on the targets).
#include "anvil/geometry/motion.hpp"
#include "anvil/geometry/target.hpp"
#include "anvil/solver.hpp"
#include "support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

namespace anvil {
namespace {

const FieldView& field(const std::vector<FieldView>& fields, const std::string& name) {
  for (const auto& f : fields)
    if (f.name == name) return f;
  throw std::out_of_range("no field " + name);
}

constexpr double dx = 0.5e-3;

// A 10 x 6 mm elastic steel block (2-D, plane strain) standing on a floor, its bottom layer
// half a spacing above it, pressed from above by a die moving down at 2 m/s: in 10 us the
// die goes 20 um (a strain of 0.33 %, about 0.8 GPa). The scheme of the forming scenes:
// the kernel correction with the consistent force, boundary detection, penalty contact.
SimulationConfig pressed_block(bool spread, bool consistent, double height = 6e-3) {
  SimulationConfig c;
  c.dimension = 2;
  c.materials = {test::steel(false)};
  c.bodies = {test::box_body(2, Vec3(0, 0, 0), Vec3(10e-3, height, 0), dx)};
  auto top = geometry::make_plane(2, Vec3(0, height, 0), -Vec3::UnitY());
  top->set_motion(geometry::make_constant_velocity(Vec3(0, -2.0, 0)));
  c.targets = {{"floor", geometry::make_plane(2, Vec3::Zero(), Vec3::UnitY())}, {"top", std::move(top)}};
  c.effects.energy = EnergyEquation{};
  c.effects.correction = KernelCorrection{.consistent_momentum = consistent};
  c.effects.boundary = BoundaryDetection{};
  PenaltyContact contact;
  contact.spread = spread;
  c.effects.contact = contact;
  c.time.end_time = 1.0;
  return c;
}

// The mean sigma_yy of each particle row (by its height in spacings) over the middle half of
// the width, away from the free sides.
std::map<long, double> row_stress(const Solver& s) {
  const auto fields = s.fields();
  const auto& x = field(fields, "position");
  const auto& stress = field(fields, "stress");
  std::map<long, double> sum, count;
  for (std::size_t i = 0; i < s.particle_count(); ++i) {
    const double px = x.values[i * x.components], py = x.values[i * x.components + 1];
    if (px < 2.5e-3 || px > 7.5e-3) continue;
    const long row = std::lround(py / dx - 0.5);
    sum[row] += stress.values[i * stress.components + 4];  // yy of the 3 x 3 tensor
    count[row] += 1;
  }
  for (auto& [row, v] : sum) v /= count[row];
  return sum;
}

std::unique_ptr<Solver> press(const SimulationConfig& c) {
  auto s = Solver::create(c);
  while (s->time() < 10e-6) s->step();
  return s;
}

// The row on the floor against the two rows above it. Without the sharing the floor's row
// carries a stress of its own: with the consistent force about half that above it (measured
// 0.52: its surface share is 1.5 times its area and that of the next row -0.45), with the
// plain force about twice (measured 2.0). Shared, the same stress: measured 1.001 and 1.007;
// the tolerance, 5 %, is the size of the difference between the second and third rows
// themselves while the die's stress wave still rings (10 us, 8 crossings of the block).
TEST(ContactSpread, TheLayerOnTheDieCarriesTheStressAboveIt) {
  for (bool consistent : {true, false}) {
    for (bool spread : {false, true}) {
      const auto s = press(pressed_block(spread, consistent));
      const auto rows = row_stress(*s);
      const double above = 0.5 * (rows.at(1) + rows.at(2));
      ASSERT_LT(above, -0.3e9) << "the block is pressed";
      const double ratio = rows.at(0) / above;
      if (spread) {
        EXPECT_NEAR(ratio, 1.0, 0.05) << "consistent " << consistent;
      } else if (consistent) {  // the defects the sharing removes: without it the test fails
        EXPECT_LT(ratio, 0.75);
      } else {
        EXPECT_GT(ratio, 1.5);
      }
    }
  }
}

// The sharing moves force between particles and keeps its sum: the contact force summed over
// the particles is minus the sum of the reactions on the targets, to round-off, and it acts
// on particles that touch no target (the rows above the floor's).
TEST(ContactSpread, KeepsTheTotalForceAndReachesTheRowsAbove) {
  const auto s = press(pressed_block(true, true));
  const auto fields = s->fields();
  const auto& x = field(fields, "position");
  const auto& f = field(fields, "contact_force");
  const auto& penetration = field(fields, "penetration");
  Vec3 total = Vec3::Zero();
  std::size_t pushed_without_touching = 0;
  for (std::size_t i = 0; i < s->particle_count(); ++i) {
    const Vec3 fi(f.values[i * f.components], f.values[i * f.components + 1], 0);
    total += fi;
    if (fi.norm() > 0 && penetration.values[i] == 0.0 && x.values[i * x.components + 1] > 0.75 * dx)
      ++pushed_without_touching;
  }
  Vec3 reactions = Vec3::Zero();
  for (const auto& r : s->reactions()) reactions += r.force;
  double scale = 0;
  for (const auto& r : s->reactions()) scale = std::max(scale, r.force.norm());
  ASSERT_GT(scale, 0);
  EXPECT_LT((total + reactions).norm(), 1e-12 * scale);
  EXPECT_GT(pushed_without_touching, 0u);
}

// The spread holds while the layers each die cuts (2h deep, 3 spacings at h = 1.5 dx) stay
// apart: a block 12 spacings high is warned about by no module, one 4 spacings high (under
// 4h between its dies) is, by the contact.
TEST(ContactSpread, WarnsWhenTwoFacingContactsShareParticles) {
  EXPECT_TRUE(press(pressed_block(true, true))->warnings().empty());
  const auto thin = press(pressed_block(true, true, 4 * dx));
  ASSERT_EQ(thin->warnings().size(), 1u);
  EXPECT_NE(thin->warnings()[0].find("contact.spread"), std::string::npos);
  EXPECT_TRUE(press(pressed_block(false, true, 4 * dx))->warnings().empty()) << "spread: none has no such limit";
}

}  // namespace
}  // namespace anvil
