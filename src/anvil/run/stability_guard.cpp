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

// In a distributed run the fields are gathered on rank 0, which checks them and tells every
// rank its verdict: all stop together, with one message.
void StabilityGuard::check(const Solver& solver) const {
  const parallel::Comm& comm = parallel::world();
  if (!comm.distributed()) return check_fields(solver);
  std::string failure;
  try {
    check_fields(solver);
  } catch (const NumericalFailure& e) {
    failure = e.what();
  }
  failure = comm.broadcast(failure);
  if (!failure.empty()) throw NumericalFailure(failure);
}

void StabilityGuard::check_fields(const Solver& solver) const {
  const auto fields = solver.fields();
  const FieldView* position = nullptr;
  const FieldView* body = nullptr;
  for (const auto& f : fields) {
    if (f.name == "position") position = &f;
    if (f.name == "body") body = &f;
  }
  const auto where = [&](std::size_t i) {
    std::string text = fmt::format("particle {}", i);
    if (body && i < body->values.size()) {
      const auto b = static_cast<std::size_t>(body->values[i]);
      if (b < config_.bodies.size()) text += fmt::format(" of body '{}'", config_.bodies[b].name);
    }
    if (position && 3 * i + 2 < position->values.size())
      text += fmt::format(" at ({:.6g}, {:.6g}, {:.6g}) m", position->values[3 * i],
                          position->values[3 * i + 1], position->values[3 * i + 2]);
    return text;
  };
  const auto fail = [&](const std::string& what) {
    throw NumericalFailure(fmt::format(
        "numerical failure at t = {:.6g} s, step {}: {}. The last good frame is on disk. Try a "
        "smaller time.cfl, more artificial viscosity (effects.viscosity), or a finer spacing.",
        solver.time(), solver.steps(), what));
  };
  for (const auto& f : fields) {
    for (std::size_t k = 0; k < f.values.size(); ++k) {
      if (!std::isfinite(f.values[k]))
        fail(fmt::format("{} is {} for {}", f.name, f.values[k], where(k / static_cast<std::size_t>(f.components))));
    }
    if (f.name == "density" && body) {
      for (std::size_t i = 0; i < f.values.size(); ++i) {
        const double ratio = f.values[i] / reference_density_[static_cast<std::size_t>(body->values[i])];
        if (ratio < settings_.density_low || ratio > settings_.density_high)
          fail(fmt::format("density is {:.4g} times the material's reference density for {} "
                           "(allowed band [{}, {}])",
                           ratio, where(i), settings_.density_low, settings_.density_high));
      }
    }
  }
  // The step that lands on the end time is as short as the time left, not collapsed.
  const bool last_step = is_last_step(config_.time, solver.time(), solver.dt());
  if (!last_step && !(solver.dt() >= settings_.min_dt_fraction * first_dt_))
    fail(fmt::format("the time step has collapsed to {:.3g} s, {:.2g} of the first step {:.3g} s", solver.dt(),
                     solver.dt() / first_dt_, first_dt_));
}

}  // namespace anvil::run
