#include "anvil/run/stability_guard.hpp"

#include "anvil/parallel/comm.hpp"
#include "anvil/step_schedule.hpp"

#include <fmt/format.h>

#include <cmath>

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
  const auto fields = solver.owned_fields();
  const FieldView* position = nullptr;
  const FieldView* body = nullptr;
  const FieldView* id = nullptr;
  for (const auto& f : fields) {
    if (f.name == "position") position = &f;
    if (f.name == "body") body = &f;
    if (f.name == "id") id = &f;
  }
  // Particle i of this rank's fields is the scene's particle id[i].
  const auto scene_index = [&](std::size_t i) {
    return id && i < id->values.size() ? static_cast<std::uint64_t>(id->values[i]) : std::uint64_t{i};
  };
  const auto where = [&](std::size_t i) {
    std::string text = fmt::format("particle {}", scene_index(i));
    if (body && i < body->values.size()) {
      const auto b = static_cast<std::size_t>(body->values[i]);
      if (b < config_.bodies.size()) text += fmt::format(" of body '{}'", config_.bodies[b].name);
    }
    if (position && 3 * i + 2 < position->values.size())
      text += fmt::format(" at ({:.6g}, {:.6g}, {:.6g}) m", position->values[3 * i],
                          position->values[3 * i + 1], position->values[3 * i + 2]);
    return text;
  };
  // The order: field, then its test (finiteness 0, density 1), then the particle's id.
  const auto order = [&](std::size_t field, std::uint64_t test, std::size_t i) {
    return (std::uint64_t{field} << 48) | (test << 47) | scene_index(i);
  };
  for (std::size_t k = 0; k < fields.size(); ++k) {
    const FieldView& f = fields[k];
    const auto c = static_cast<std::size_t>(f.components);
    for (std::size_t v = 0; v < f.values.size(); ++v)
      if (!std::isfinite(f.values[v]))
        return Failure{order(k, 0, v / c), fmt::format("{} is {} for {}", f.name, f.values[v], where(v / c))};
    if (f.name == "density" && body) {
      for (std::size_t i = 0; i < f.values.size(); ++i) {
        const double ratio = f.values[i] / reference_density_[static_cast<std::size_t>(body->values[i])];
        if (ratio < settings_.density_low || ratio > settings_.density_high)
          return Failure{order(k, 1, i),
                         fmt::format("density is {:.4g} times the material's reference density for {} "
                                     "(allowed band [{}, {}])",
                                     ratio, where(i), settings_.density_low, settings_.density_high)};
      }
    }
  }
  return std::nullopt;
}

}  // namespace anvil::run
