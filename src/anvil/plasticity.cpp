#include "anvil/exact_sum.hpp"
#include "anvil/materials/strength.hpp"
#include "anvil/parallel/comm.hpp"
#include "anvil/passes.hpp"

#include <type_traits>
#include <variant>

namespace anvil {

// J2 return map after the stress update (method.md section 1): the strength model is chosen
// once per body. The map accumulates the equivalent plastic strain, its rate (for
// heating.cpp and the output) and the plastic work V sigma_y dep of the step, which it
// returns: summed exactly over all ranks' particles (exact_sum.hpp), so every rank returns
// the same bits.
template <int Dim>
double return_map(Particles<Dim>& p, const std::vector<Material>& materials, double dt,
                  PlasticFields plastic, const std::vector<double>* temperature) {
  ExactSum work;
  for_each_plastic_body(p.bodies, materials, [&](const auto& body, const Material& mat, const auto& model) {
    ExactSum body_work;
#pragma omp parallel for schedule(static) reduction(exact : body_work) if (threaded(p.owned))
    for (std::size_t i = body.begin; i < body.end; ++i) {
      const FlowState state{plastic.strain[i], plastic.strain_rate[i],
                            temperature ? (*temperature)[i] : mat.initial_temperature};
      Mat3 S = stress_matrix<Dim>(p.S[i]);
      const double dep = anvil::return_map(model, S, mat.shear_modulus, state, dt);
      p.S[i] = stress_components<Dim>(S);
      plastic.strain[i] += dep;
      plastic.strain_rate[i] = dt > 0.0 ? dep / dt : 0.0;
      // The work at the stress the return landed on (for Johnson-Cook the flow stress at
      // the step's end state).
      const FlowState after{plastic.strain[i], plastic.strain_rate[i], state.temperature};
      if (dep > 0.0) body_work.add(p.m[i] / p.rho[i] * flow_stress(model, after) * dep);
    }
    work += body_work;
  });
  work.add_over_ranks(parallel::world());
  return work.value();
}

template double return_map<2>(Particles<2>&, const std::vector<Material>&, double, PlasticFields,
                              const std::vector<double>*);
template double return_map<3>(Particles<3>&, const std::vector<Material>&, double, PlasticFields,
                              const std::vector<double>*);

}  // namespace anvil
