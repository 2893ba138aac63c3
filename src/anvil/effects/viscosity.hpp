#pragma once
// The artificial viscosity's scene parameters (effects.viscosity; module: viscosity.cpp).

namespace anvil {

struct ArtificialViscosity {  // Monaghan
  double alpha = 1.0;
  double beta = 2.0;
  double eta_squared = 0.01;  // eta^2 / h^2
  // Scales Pi_ij by the pair mean of a per-particle compression share (viscosity_lanes.hpp):
  // off, the paper's viscosity everywhere two particles approach.
  bool compression_switch = false;
};

}  // namespace anvil
