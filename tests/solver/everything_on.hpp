#pragma once
// A scene with every effect on (Johnson-Cook plasticity with heating, energy, viscosity,
// kernel correction, boundary detection, contact with friction on a moving plane, XSPH,
// artificial stress), and everything a run can read from a solver, as bytes: for the tests
// that require two solvers to hold bit-identical states.

#include "anvil/geometry/motion.hpp"
#include "anvil/geometry/target.hpp"
#include "anvil/solver.hpp"
#include "support.hpp"

#include <memory>
#include <string>

namespace anvil::test {

// A Johnson-Cook block sliding into a plane that moves up to meet it: contact with friction,
// plasticity and heating happen within the first few dozen steps.
inline SimulationConfig everything_on(int dim) {
  SimulationConfig c;
  c.dimension = dim;
  Material m = test::steel(true);
  m.strength = JohnsonCookStrength{90e6, 292e6, 0.31, 0.025, 1.09, 1.0, 1356, 298};
  m.specific_heat = 383;
  c.materials = {m};
  const double dx = dim == 2 ? 0.5e-3 : 1e-3;
  const Vec3 lo(0, 0.02 * dx, 0);
  const Vec3 hi = dim == 2 ? Vec3(10e-3, lo.y() + 5e-3, 0) : Vec3(8e-3, lo.y() + 4e-3, 8e-3);
  BodyParticles b = test::box_body(dim, lo, hi, dx);
  b.velocity = Vec3(30, -150, 0);
  c.bodies = {b};
  std::shared_ptr<geometry::RigidTarget> floor = geometry::make_plane(dim, Vec3::Zero(), Vec3::UnitY());
  floor->set_motion(geometry::make_constant_velocity(Vec3(0, 20, 0)));
  c.targets = {{"floor", floor}};
  c.effects.energy = EnergyEquation{};
  c.effects.viscosity = ArtificialViscosity{};
  c.effects.correction = KernelCorrection{};
  c.effects.boundary = BoundaryDetection{};
  c.effects.contact = PenaltyContact{};
  c.effects.contact->friction = Friction{0.3};
  c.effects.xsph = Xsph{};
  c.effects.artificial_stress = ArtificialStress{};
  c.effects.heating = Heating{};
  c.time.end_time = 1.0;
  return c;
}

// Everything a run reads from a solver, as bytes: equal strings are bit-identical states as
// far as anyone can observe.
inline std::string observable(const Solver& s) {
  std::string bytes;
  const auto add = [&](const void* p, std::size_t n) { bytes.append(static_cast<const char*>(p), n); };
  const auto add_double = [&](double x) { add(&x, sizeof x); };
  for (const FieldView& f : s.fields()) {
    bytes += f.name;
    add(f.values.data(), f.values.size_bytes());
  }
  const EnergyBalance e = s.energy();
  for (double x : {e.kinetic, e.internal, e.plastic_work, e.viscous_dissipation, e.contact_work,
                   e.friction_work, e.balance_error})
    add_double(x);
  for (const TargetReaction& r : s.reactions()) {
    add(r.force.data(), sizeof(double) * 3);
    add(r.moment.data(), sizeof(double) * 3);
  }
  for (double x : {s.time(), s.dt(), s.max_penetration(), static_cast<double>(s.steps())}) add_double(x);
  return bytes;
}

}  // namespace anvil::test
