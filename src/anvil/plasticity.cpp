#include "anvil/exact_sum.hpp"
#include "anvil/isa.hpp"
#include "anvil/lanes.hpp"
#include "anvil/materials/strength.hpp"
#include "anvil/parallel/comm.hpp"
#include "anvil/passes.hpp"

#include <type_traits>
#include <variant>
#include <vector>

namespace anvil {

namespace {

// The radial return of an elastic-perfectly plastic body (strength.cpp's radial_return and
// von_mises) four particles at a time, each lane one particle, with the same operations in
// the same order: J2 = S:S / 2 summed as Eigen sums a 3x3 matrix's nine entries (the zero
// entries of a 2-D state included), then the step's strain, rate and work as the loop below
// has them. The same bits (the oracle of plasticity_test.cpp); returns the body's work.
template <int Dim>
ExactSum radial_return_lanes(Particles<Dim>& p, std::size_t begin, std::size_t end, double G, double yield,
                             double dt, PlasticFields plastic) {
  using namespace lanes;
  constexpr int components = Dim == 2 ? 4 : 6;
  struct alignas(64) Work {  // each thread's sum on cache lines of its own
    ExactSum sum;
  };
  std::vector<Work> work(static_cast<std::size_t>(omp_get_max_threads()));
  for_each_block_of_four(begin, end, threaded(p.owned), [&](std::size_t i, std::size_t n, int thread) ANVIL_INLINE {
    const U4 lane = particles_from(i, n);
    const auto s = gather_rows<components>(p.S.data()->data(), lane, components);
    // The squares in Eigen's column-major order: xx, yx, zx, xy, yy, zy, xz, yz, zz.
    const D4 z = zero();
    const D4 xx = s[0] * s[0], yy = s[1] * s[1];
    const D4 xy = Dim == 2 ? s[2] * s[2] : s[3] * s[3];
    const D4 zz = Dim == 2 ? s[3] * s[3] : s[2] * s[2];
    const D4 yz = Dim == 2 ? z : s[4] * s[4], xz = Dim == 2 ? z : s[5] * s[5];
    const D4 e[9] = {xx, xy, xz, xy, yy, yz, xz, yz, zz};
    // Eigen's order for nine entries: the two-entry packets (0, 1), (2, 3), (4, 5) and
    // (6, 7) added lane by lane as a tree, the two lanes added, then entry 8.
    const D4 sum = (((e[0] + e[2]) + (e[4] + e[6])) + ((e[1] + e[3]) + (e[5] + e[7]))) + e[8];
    const D4 j2 = 0.5 * sum;
    const D4 sigma_eq = lanes::sqrt(3.0 * j2);
    const M4 elastic = sigma_eq <= yield;  // a NaN yields, as in radial_return
    const D4 factor = yield / sigma_eq;
    const D4 dep = select(elastic, zero(), (sigma_eq - yield) / (3.0 * G));
    for (std::size_t l = 0; l < n; ++l) {
      const std::size_t k = i + l;
      if (!elastic[l])
        for (int c = 0; c < components; ++c) p.S[k][c] = s[static_cast<std::size_t>(c)][l] * factor[l];
      plastic.strain[k] += dep[l];
      plastic.strain_rate[k] = dt > 0.0 ? dep[l] / dt : 0.0;
      if (dep[l] > 0.0) work[static_cast<std::size_t>(thread)].sum.add(p.m[k] / p.rho[k] * yield * dep[l]);
    }
  });
  ExactSum total;
  for (const auto& w : work) total += w.sum;
  return total;
}

}  // namespace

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
    if constexpr (std::is_same_v<std::decay_t<decltype(model)>, PerfectPlasticStrength>) {
      work += radial_return_lanes(p, body.begin, body.end, mat.shear_modulus, model.yield_stress, dt, plastic);
    } else {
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
    }
  });
  work.add_over_ranks(parallel::world());
  return work.value();
}

template double return_map<2>(Particles<2>&, const std::vector<Material>&, double, PlasticFields,
                              const std::vector<double>*);
template double return_map<3>(Particles<3>&, const std::vector<Material>&, double, PlasticFields,
                              const std::vector<double>*);

}  // namespace anvil
