#pragma once
// The validated description of a simulation: what the scene parser produces and the solver
// consumes. Everything here is already checked (ranges, combinations); the solver trusts it.
// An effect the scene does not call for is an empty std::optional and costs nothing.

#include "anvil/effects/table.hpp"
#include "anvil/geometry/target.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace anvil {

using Vec3 = Eigen::Vector3d;

// ---- Materials (method.md section 1) ------------------------------------------------

struct LinearEos {  // p = K mu, mu = rho/rho0 - 1
  double bulk_modulus;  // K, Pa
};
struct MieGruneisenEos {  // the paper's EOS
  double c0;      // bulk sound speed, m/s
  double s;       // Hugoniot slope
  double gamma0;  // Gruneisen coefficient
};
using EquationOfState = std::variant<LinearEos, MieGruneisenEos>;

struct ElasticStrength {};
struct PerfectPlasticStrength {  // J2, radial return
  double yield_stress;  // Y0, Pa
};
struct JohnsonCookStrength {  // (A + B eps_p^n)(1 + C ln(epsdot*))(1 - T*^m)
  double A, B, n, C, m;
  double reference_strain_rate;  // eps0, 1/s
  double melt_temperature;       // Tm, K
  double room_temperature;       // Tr, K
};
// Zerilli-Armstrong (J. Appl. Phys. 61 (1987) 1816), its two forms in one expression:
// C0 + (C1 + C2 eps_p^1/2) exp(-C3 T + C4 T ln(epsdot*)) + C5 eps_p^n, T absolute; fcc
// metals C1 = C5 = 0, bcc metals C2 = 0; C0 holds the athermal stress and the grain-size term
// k l^-1/2.
struct ZerilliArmstrongStrength {
  double C0, C1, C2, C5;         // Pa
  double C3, C4;                 // 1/K
  double n;
  double reference_strain_rate;  // epsdot* = epsdot / this, 1/s
};
using StrengthModel =
    std::variant<ElasticStrength, PerfectPlasticStrength, JohnsonCookStrength, ZerilliArmstrongStrength>;

struct Material {
  std::string name;
  double density;        // rho0, kg/m^3
  double shear_modulus;  // G, Pa
  EquationOfState eos;
  StrengthModel strength;
  double specific_heat = 0.0;          // cp, J/(kg K); used when heating is on
  double taylor_quinney = 0.9;         // share of plastic work turned into heat
  double initial_temperature = 293.15; // K
};

// K (linear EOS: as given; Mie-Gruneisen: rho0 c0^2), E = 9KG/(3K+G) (method.md section 3).
double bulk_modulus(const Material& m);
double youngs_modulus(const Material& m);

// ---- Bodies: particles already generated from the scene's shapes ----------------------

struct BodyParticles {
  std::string name;
  int material;                    // index into SimulationConfig::materials
  double spacing;                  // initial particle spacing dx, m
  double h_over_spacing = 1.5;     // the paper's NPH
  std::vector<Vec3> positions;     // z = 0 in 2-D
  std::vector<double> volumes;     // m^3 (2-D: m^2 times unit depth)
  Vec3 velocity = Vec3::Zero();    // initial velocity of every particle
};

// ---- Rigid targets ---------------------------------------------------------------------

struct Target {
  std::string name;
  std::shared_ptr<const geometry::RigidTarget> surface;
};

// ---- Effects: each present only when the scene calls for it ---------------------------
// One optional member per keyed line of the table of effects (effects/table.hpp), named as
// the scene's key and typed by the effect's parameters, declared in the effect's header:
// effects.contact is a std::optional<PenaltyContact> (effects/contact.hpp), and so on.

enum class KernelType { cubic_spline, wendland_c2 };

struct Effects {
  KernelType kernel = KernelType::cubic_spline;
#define ANVIL_MEMBER(NAME, Parameters, ORDER) std::optional<Parameters> NAME;
#define ANVIL_NO_MEMBER(NAME, ORDER)
  ANVIL_EFFECTS(ANVIL_MEMBER, ANVIL_NO_MEMBER)
#undef ANVIL_MEMBER
#undef ANVIL_NO_MEMBER
};

struct TimeControl {
  double end_time;                     // s
  double cfl = 0.3;                    // dt <= cfl * h / (c + |v|)
  std::optional<double> fixed_dt;      // when set, no adaptive step (tests)
  // Tool-speed scaling: the targets' motions play this many times faster and the scene's
  // end time and output intervals are divided by it (end_time here is already divided).
  double tool_speed_scale = 1.0;
};

struct SimulationConfig {
  int dimension = 3;  // 2: plane strain in the x-y plane; 3: space
  std::vector<Material> materials;
  std::vector<BodyParticles> bodies;
  std::vector<Target> targets;
  Effects effects;
  TimeControl time;
  // Whether the neighbour list stores each pair's W and dW/dr (the default, faster) or the
  // passes evaluate them from the positions (--low-memory: a sixth of the pair slots' bytes).
  // The results are the same bit for bit (neighbour_search.hpp, pair_kernel.hpp).
  bool store_pairs = true;
};

}  // namespace anvil
