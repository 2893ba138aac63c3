#pragma once
// Penalty contact's scene parameters (effects.contact; module: contact.cpp).

#include <optional>

namespace anvil {

struct Friction {  // Coulomb, regularised by a tangential penalty
  double coefficient;               // mu
  double tangential_stiffness = 1;  // tangential penalty relative to the normal one
};
struct PenaltyContact {  // eqs (22)-(27)
  double rate_factor = 1.0;   // scales rho c deltadot
  double depth_factor = 1.0;  // scales E delta / h0
  // A particle that already penetrates a target at t = 0 (placed on or just inside its
  // surface): false, the paper's penalty from the first step; true, that depth is allowed
  // and only what goes beyond it is penalised, the allowance shrinking as the particle
  // comes out (penalty_contact.cpp).
  bool allow_initial_penetration = false;
  // false: the force of (24) acts on the penetrating particle, as in the paper; true
  // (spread: kernel): it is shared out over the particles within that particle's kernel in
  // proportion to their share of the surface (contact_spread.cpp).
  bool spread = false;
  std::optional<Friction> friction;
};
// How far from a particle the contact (penalty_contact.cpp) looks for a target surface: its
// contact radius R = dx/2 and four smoothing lengths h0 more. Farther inside, the body has
// failed anyway; the radius only lets mesh queries stop early.
inline double contact_reach(double R, double h0) { return R + 4.0 * h0; }

}  // namespace anvil
