#include "anvil/run/stability_guard.hpp"

#include "anvil/parallel/comm.hpp"
#include "anvil/step_schedule.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <vector>

namespace anvil::run {

StabilityGuard::StabilityGuard(const SimulationConfig& config, double first_dt, GuardSettings settings)
    : config_(config), first_dt_(first_dt), settings_(settings) {
  for (const auto& b : config.bodies)
    reference_density_.push_back(config.materials[static_cast<std::size_t>(b.material)].density);
}

// Each rank checks its own particles; in a distributed run rank 0 picks the failure that
// comes first in the one-process order and tells every rank: all stop together, with the
// message one process gives.
void StabilityGuard::check(const Solver& solver) const {
  const parallel::Comm& comm = parallel::world();
  std::optional<Failure> failure = first_failure(solver);
  if (comm.distributed()) {
    parallel::Bytes mine;
    if (failure) {
      parallel::append(mine, failure->order);
      parallel::append(mine, failure->what.data(), failure->what.size());
    }
    std::string chosen;
    if (comm.root()) {
      std::optional<Failure> first;
      for (const parallel::Bytes& theirs : comm.gather(mine)) {
        if (theirs.empty()) continue;
        parallel::Reader in(theirs);
        Failure f{in.read<std::uint64_t>(), std::string(theirs.size() - sizeof(std::uint64_t), ' ')};
        in.read(f.what.data(), f.what.size());
        if (!first || f.order < first->order) first = std::move(f);
      }
      if (first) chosen = first->what;
    } else {
      comm.gather(mine);
    }
    chosen = comm.broadcast(chosen);
    failure.reset();
    if (!chosen.empty()) failure = Failure{0, chosen};
  }
  if (failure) throw NumericalFailure(message(solver, failure->what));
  // The step that lands on the end time is as short as the time left, not collapsed (dt is
  // the same on every rank).
  const bool last_step = is_last_step(config_.time, solver.time(), solver.dt());
  if (!last_step && !(solver.dt() >= settings_.min_dt_fraction * first_dt_))
    throw NumericalFailure(message(solver, fmt::format("the time step has collapsed to {:.3g} s, {:.2g} of the first step {:.3g} s",
                                                       solver.dt(), solver.dt() / first_dt_, first_dt_)));
}

std::string StabilityGuard::message(const Solver& solver, const std::string& what) const {
  return fmt::format(
      "numerical failure at t = {:.6g} s, step {}: {}. The last good frame is on disk. Try a "
      "smaller time.cfl, more artificial viscosity (effects.viscosity), or a finer spacing.",
      solver.time(), solver.steps(), what);
}

std::optional<StabilityGuard::Failure> StabilityGuard::first_failure(const Solver& solver) const {
  // One field at a time, the particles as the solver stores them (Solver::visit_stored_fields):
  // the check holds one field's copy and the bodies and ids, and puts nothing in id order.
  std::vector<double> body, id;
  const std::string body_and_id[] = {"body", "id"};
  solver.visit_stored_fields(
      [&](const FieldView& f) { (f.name == "body" ? body : id).assign(f.values.begin(), f.values.end()); },
      body_and_id);
  // Stored particle s is the scene's particle id[s].
  const auto scene_index = [&](std::size_t s) {
    return s < id.size() ? static_cast<std::uint64_t>(id[s]) : std::uint64_t{s};
  };
  // The order: field, then its test (finiteness 0, density 1), then the particle's id.
  const auto order = [&](std::size_t field, std::uint64_t test, std::size_t s) {
    return (std::uint64_t{field} << 48) | (test << 47) | scene_index(s);
  };
  struct Found {
    std::uint64_t order;
    std::size_t particle;  // stored index
    std::string what;      // the message, without where the particle is
    bool band;             // the density band's (which names the band after the particle)
  };
  std::optional<Found> found;
  // Within a field, the failing particle of smallest id: the first in the scene's order.
  const auto take = [&](std::uint64_t o, std::size_t s, const auto& what, bool band) {
    if (!found || o < found->order) found = Found{o, s, what(), band};
  };
  std::size_t k = 0;
  solver.visit_stored_fields([&](const FieldView& f) {
    const std::size_t field = k++;
    if (found) return;  // a failure of an earlier field comes first
    const auto c = static_cast<std::size_t>(f.components);
    for (std::size_t s = 0; s * c < f.values.size(); ++s)
      for (std::size_t q = 0; q < c; ++q)
        if (const double v = f.values[s * c + q]; !std::isfinite(v)) {
          take(order(field, 0, s), s, [&] { return fmt::format("{} is {}", f.name, v); }, false);
          break;
        }
    if (found || f.name != "density" || body.empty()) return;
    for (std::size_t s = 0; s < f.values.size(); ++s) {
      const double ratio = f.values[s] / reference_density_[static_cast<std::size_t>(body[s])];
      if (ratio < settings_.density_low || ratio > settings_.density_high)
        take(order(field, 1, s), s,
             [&] { return fmt::format("density is {:.4g} times the material's reference density", ratio); }, true);
    }
  });
  if (!found) return std::nullopt;
  // Where the particle is: its position read only now, for the message.
  const std::size_t s = found->particle;
  std::string where = fmt::format("particle {}", scene_index(s));
  if (s < body.size()) {
    const auto b = static_cast<std::size_t>(body[s]);
    if (b < config_.bodies.size()) where += fmt::format(" of body '{}'", config_.bodies[b].name);
  }
  const std::string position[] = {"position"};
  solver.visit_stored_fields(
      [&](const FieldView& f) {
        if (3 * s + 2 < f.values.size())
          where += fmt::format(" at ({:.6g}, {:.6g}, {:.6g}) m", f.values[3 * s], f.values[3 * s + 1],
                               f.values[3 * s + 2]);
      },
      position);
  return Failure{found->order, found->band ? fmt::format("{} for {} (allowed band [{}, {}])", found->what, where,
                                                         settings_.density_low, settings_.density_high)
                                           : fmt::format("{} for {}", found->what, where)};
}

}  // namespace anvil::run
