// The neighbour pass alone, in pair interactions per second, against a plain density sum over
// the same pairs: a jittered 3-D lattice (about 58 neighbours within 2h, h = 1.2 spacing) or a
// 2-D one (h = 1.5 spacing, about 28), stored in cell order as the solver keeps it. "build"
// is the cell search for the candidates (skin 0.2 h), "refresh" the per-step pass that keeps
// the candidates within support and evaluates W and dW/dr for them (the solver's
// "neighbours" stage between builds), "density" sum_j m_j W(r_ij) and sum_j m_j F_ij with the
// kernel evaluated in the loop, "density_stored" the same reading the stored W_ij and F_ij.
// tools/bench runs it.
#include "anvil/isa.hpp"
#include "anvil/kernels.hpp"
#include "anvil/lanes.hpp"
#include "anvil/neighbour_search.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

namespace {

using anvil::KernelType;
using anvil::NeighbourList;

template <int Dim>
struct Cloud {
  using Vec = typename NeighbourList<Dim>::Vec;
  std::vector<Vec> x;
  std::vector<double> h, m, rho;
  NeighbourList<Dim> nl;
  double skin;
  explicit Cloud(std::size_t n) {
    const auto side = static_cast<std::size_t>(std::llround(std::pow(double(n), 1.0 / Dim)));
    const double dx = 1.0, hh = Dim == 3 ? 1.2 : 1.5;
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> jitter(-0.05, 0.05);
    std::size_t total = 1;
    for (int d = 0; d < Dim; ++d) total *= side;
    for (std::size_t q = 0; q < total; ++q) {
      Vec p;
      std::size_t rest = q;
      for (int d = 0; d < Dim; ++d) {
        p[d] = (double(rest % side) + jitter(rng)) * dx;
        rest /= side;
      }
      x.push_back(p);
    }
    h.assign(x.size(), hh * dx);
    m.assign(x.size(), 1.0);
    rho.assign(x.size(), 0.0);
    skin = 0.2 * hh * dx;
    // Cell order, as the solver stores the particles.
    const auto order = nl.cell_order(x, h, 2.0, skin);
    std::vector<Vec> sorted(x.size());
    for (std::size_t q = 0; q < x.size(); ++q) sorted[q] = x[order[q]];
    x = sorted;
    nl.build(x, h, x.size(), 2.0, skin);
    nl.evaluate_kernel(x, h, KernelType::cubic_spline);
  }
};

template <int Dim>
void BM_Build(benchmark::State& state) {
  Cloud<Dim> c(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) c.nl.build(c.x, c.h, c.x.size(), 2.0, c.skin);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(c.nl.candidate.size()));
  c.nl.evaluate_kernel(c.x, c.h, KernelType::cubic_spline);  // for the pair count
  state.counters["neighbours"] = double(c.nl.pair_count()) / double(c.x.size());
  state.counters["candidates"] = double(c.nl.candidate.size()) / double(c.x.size());
}

template <int Dim>
void BM_Refresh(benchmark::State& state) {
  Cloud<Dim> c(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) c.nl.evaluate_kernel(c.x, c.h, KernelType::cubic_spline);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(c.nl.candidate.size()));
  state.counters["neighbours"] = double(c.nl.pair_count()) / double(c.x.size());
}

// The two ways a pass can have a pair's W and dW/dr / r: evaluated from the positions in the
// pass (what storing only the neighbour indices would ask of every pass: a square root, a
// division and the kernel's polynomial per pair) or read from the refresh's arrays. Both in
// four lanes as the solver's passes run (lanes.hpp, for_each_particle).
template <int Dim>
void BM_Density(benchmark::State& state) {
  using namespace anvil::lanes;
  using Kernel = anvil::CubicSplineKernel<Dim>;
  Cloud<Dim> c(static_cast<std::size_t>(state.range(0)));
  const auto& nl = c.nl;
  const double* xs = c.x.data()->data();
  for (auto _ : state) {
    anvil::for_each_particle(c.x.size(), [&](std::size_t i) ANVIL_INLINE {
      D4 sum = zero(), grad = zero();
      const double inv_h = 1.0 / c.h[i];  // one h for all, as the refresh's common case
      double scale = Kernel::sigma * inv_h;
      for (int d = 1; d < Dim; ++d) scale *= inv_h;
      const std::size_t end = nl.end(i);
      for (std::size_t k = nl.begin(i); k < end; k += width) {
        const Block b = block(&nl.j[k], end - k, static_cast<std::uint32_t>(i));
        const auto xj = gather_rows<Dim>(xs, b.j, Dim);
        D4 r2 = zero();
        for (int d = 0; d < Dim; ++d) {
          const D4 dx = c.x[i][d] - xj[d];
          r2 = d == 0 ? dx * dx : r2 + dx * dx;
        }
        const D4 r = anvil::lanes::sqrt(r2);
        const D4 q = r * inv_h;
        const D4 inv_r = select(r > 0.0, 1.0 / r, zero());
        const D4 mj = where(b.valid, gather(c.m.data(), b.j));
        sum += mj * (scale * Kernel::shape(q));
        grad += mj * (scale * inv_h * Kernel::shape_derivative(q) * inv_r);
      }
      c.rho[i] = c.m[i] * nl.w_self[i] + fold(sum) + 1e-300 * fold(grad);
    });
    benchmark::DoNotOptimize(c.rho.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(nl.pair_count()));
  state.counters["neighbours"] = double(nl.pair_count()) / double(c.x.size());
}

template <int Dim>
void BM_DensityStored(benchmark::State& state) {
  using namespace anvil::lanes;
  Cloud<Dim> c(static_cast<std::size_t>(state.range(0)));
  const auto& nl = c.nl;
  for (auto _ : state) {
    anvil::for_each_particle(c.x.size(), [&](std::size_t i) ANVIL_INLINE {
      D4 sum = zero(), grad = zero();
      const std::size_t end = nl.end(i);
      for (std::size_t k = nl.begin(i); k < end; k += width) {
        const Block b = block(&nl.j[k], end - k, static_cast<std::uint32_t>(i));
        const D4 mj = where(b.valid, gather(c.m.data(), b.j));
        sum += mj * load(&nl.w[k], end - k);
        grad += mj * load(&nl.f[k], end - k);
      }
      c.rho[i] = c.m[i] * nl.w_self[i] + fold(sum) + 1e-300 * fold(grad);
    });
    benchmark::DoNotOptimize(c.rho.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(nl.pair_count()));
  state.counters["neighbours"] = double(nl.pair_count()) / double(c.x.size());
}

}  // namespace

BENCHMARK(BM_Build<2>)->Arg(100000)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_Refresh<2>)->Arg(100000)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_Density<2>)->Arg(100000)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_DensityStored<2>)->Arg(100000)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_Build<3>)->Arg(100000)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_Refresh<3>)->Arg(100000)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_Density<3>)->Arg(100000)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_DensityStored<3>)->Arg(100000)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK_MAIN();
