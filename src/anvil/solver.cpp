// Solver::create and the SPH solver behind it. The step is built once from the configuration
// as an ordered list of named stages (stages() reports them): the core's and those of the
// effects' modules (effects/); an effect the scene does not call for has no module, so it
// adds no stage, allocates no field and adds no output. The dimension and the
// kernel-correction choice are made here, once, never inside a particle loop.

#include "anvil/effects/effect.hpp"
#include "anvil/energy_ledger.hpp"
#include "anvil/kernels.hpp"
#include "anvil/materials/strength.hpp"
#include "anvil/output/checkpoint_file.hpp"
#include "anvil/parallel/halo.hpp"
#include "anvil/parallel/partition.hpp"
#include "anvil/passes.hpp"
#include "anvil/rules.hpp"
#include "anvil/solver.hpp"
#include "anvil/step_schedule.hpp"

#include <fmt/format.h>

#include <time.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <variant>

namespace anvil {

namespace {

// CPU time of all threads: on a shared machine it counts the work, not the waits for a core.
double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Every problem of the configuration (rules.hpp), all reported at once before anything is
// allocated.
void check(const SimulationConfig& c) {
  const std::vector<ConfigProblem> problems = validate(c);
  if (problems.empty()) return;
  std::string all = "cannot build the solver:";
  for (const auto& p : problems) all += fmt::format("\n  {}: {}", p.key, p.message);
  throw std::invalid_argument(all);
}

template <int Dim>
class SphSolver final : public Solver {
 public:
  explicit SphSolver(SimulationConfig config)
      : cfg_(std::move(config)), comm_(parallel::world()), state_(cfg_, p_, nl_, rk_) {
    nl_.store_pairs = cfg_.store_pairs;
    allocate_core();
    // The particles are placed: the bodies' positions and volumes are not needed again.
    for (auto& b : cfg_.bodies) {
      std::vector<Vec3>().swap(b.positions);
      std::vector<double>().swap(b.volumes);
    }
    if (comm_.distributed()) {
      halo_ = std::make_unique<parallel::Halo<Dim>>(comm_, p_, rk_);
      state_.exchange = [this](const std::vector<std::string>& names) { halo_->update(names); };
    }
    modules_ = make_effects(state_, p_);
    for (auto& m : modules_) m->connect(p_);
    for (auto& m : modules_) m->add_outputs(p_);
    build_stages();
    ledger_ = std::make_unique<EnergyLedger<Dim>>(p_, modules_, cfg_.effects.energy.has_value(),
                                                 cfg_.effects.gravity.has_value(), comm_);
    // The first evaluation gives the rates the first kick needs (dt = 0: no history moves).
    for (auto& s : stages_)
      if (s.info.evaluation) s.run();
    choose_time_step();
    ledger_->start(state_.friction_power);
  }
  SphSolver(const SphSolver&) = delete;  // the modules and output callbacks point into this object
  SphSolver& operator=(const SphSolver&) = delete;

  void step() override {
    if (!timing_) {
      for (auto& s : stages_) s.run();
    } else {
      for (auto& s : stages_) {
        const double start = process_cpu_seconds();
        s.run();
        s.seconds += process_cpu_seconds() - start;
      }
    }
  }
  void time_stages(bool on) override {
    timing_ = on;
    for (auto& s : stages_) s.seconds = 0.0;
  }
  std::vector<std::pair<std::string, double>> stage_seconds() const override {
    std::vector<std::pair<std::string, double>> out;
    for (const auto& s : stages_) out.emplace_back(s.info.name, s.seconds);
    return out;
  }
  double time() const override { return state_.time; }
  double dt() const override { return state_.dt; }
  std::int64_t steps() const override { return state_.steps; }
  std::int64_t neighbour_builds() const override { return neighbour_builds_; }
  std::size_t particle_count() const override { return total_particles_; }
  std::vector<StageInfo> stages() const override {
    std::vector<StageInfo> out;
    for (const auto& s : stages_) out.push_back(s.info);
    return out;
  }
  std::vector<std::string> effects() const override {
    std::vector<std::string> names;
    for (const auto& m : modules_) names.push_back(m->name());
    return names;
  }
  std::vector<std::string> particle_fields() const override {
    std::vector<std::string> names;
    p_.for_each_array([&](const auto& name, const auto&) { names.emplace_back(name); });
    return names;
  }
  // The fields in the scene's particle order (Particles::id), whatever order the particles
  // are stored in; in a distributed run all on rank 0 (empty elsewhere).
  std::vector<FieldView> fields() const override {
    if (comm_.distributed()) return gathered_fields();
    return owned_fields();
  }
  // This rank's particles in the order of their ids (one process: the scene's order).
  std::vector<FieldView> owned_fields() const override {
    order_by_id();
    scratch_.resize(p_.outputs.size());
    std::vector<FieldView> views;
    for (std::size_t k = 0; k < p_.outputs.size(); ++k) {
      fill_owned(k, stored_order_, scratch_[k]);
      views.push_back({p_.outputs[k].name, p_.outputs[k].components, scratch_[k]});
    }
    return views;
  }
  void visit_stored_fields(const std::function<void(const FieldView&)>& visit,
                           std::span<const std::string> names) const override {
    std::vector<double> stored;  // one field's, freed on return
    for (const auto& out : p_.outputs) {
      if (!names.empty() && std::find(names.begin(), names.end(), out.name) == names.end()) continue;
      out.fill(stored);
      const std::size_t values = p_.owned * static_cast<std::size_t>(out.components);
      if (stored.size() < values)
        throw std::logic_error(fmt::format("output field '{}' has {} values for {} particles", out.name,
                                           stored.size(), p_.owned));
      visit({out.name, out.components, std::span<const double>(stored.data(), values)});
    }
  }
  void release_until_next_step() override {
    nl_.release_pairs();
    p_.release_scratch();
  }
  void release_scratch() override { p_.release_scratch(); }
  void release_field_views() const override {
    scratch_ = {};
    stored_order_ = {};
  }
  std::vector<std::string> warnings() const override {
    std::vector<std::string> out;
    for (const auto& m : modules_)
      if (std::string w = m->warning(); !w.empty()) out.push_back(std::move(w));
    return out;
  }

  std::vector<std::pair<std::string, std::size_t>> memory_use() const override {
    std::size_t scratch = stored_order_.capacity() * sizeof(double) + id_order_.capacity() * sizeof(std::uint32_t);
    for (const auto& a : scratch_) scratch += a.capacity() * sizeof(double);
    std::vector<std::pair<std::string, std::size_t>> out{{"particle arrays", p_.array_bytes()},
                                                         {"neighbour pair slots", nl_.slot_bytes()},
                                                         {"neighbour list, other", nl_.other_bytes()},
                                                         {"pass scratch", p_.scratch_bytes()}};
    for (const auto& m : modules_) {
      const auto parts = m->memory();
      out.insert(out.end(), parts.begin(), parts.end());
    }
    out.emplace_back("output scratch", scratch);
    return out;
  }
  Distribution distribution() const override {
    Distribution d;
    d.ranks = comm_.size();
    d.min_particles = static_cast<std::size_t>(comm_.min(static_cast<double>(p_.owned)));
    d.max_particles = static_cast<std::size_t>(comm_.max(static_cast<double>(p_.owned)));
    d.halo_share = comm_.sum(static_cast<double>(p_.size() - p_.owned)) / static_cast<double>(std::max<std::size_t>(1, total_particles_));
    if (halo_) {
      d.halo_bytes = comm_.sum(halo_->bytes_sent());
      d.messages = comm_.sum(halo_->messages());
      d.halo_seconds = comm_.max(halo_->seconds());
    }
    d.rebalances = rebalances_;
    return d;
  }
  EnergyBalance energy() const override { return ledger_->energy(); }
  std::vector<TargetReaction> reactions() const override { return state_.reactions; }
  double max_penetration() const override { return state_.max_penetration; }

  void write_state(output::CheckpointWriter& out) const override {
    if (comm_.distributed()) return const_cast<SphSolver*>(this)->write_distributed(out);
    const_cast<SphSolver*>(this)->persist(out);  // given a writer, persist only reads
    for (const auto& m : modules_) m->save(out);
  }
  void read_state(output::CheckpointReader& in) override {
    if (comm_.distributed()) return read_distributed(in);
    persist(in);
    for (auto& m : modules_) m->load(in);
    // ---- neighbour-list state: what is rebuilt from restored data rather than stored ----
    // The list is a function of x_at_build (restored with the particle arrays). Building it
    // again repeats the last build, already counted in the restored builds_since_reorder_.
    const int builds = builds_since_reorder_;
    rebuild_neighbours();
    builds_since_reorder_ = builds;
  }

 private:
  // Everything that outlives a step, one list for saving and restoring (with what each
  // module saves). A member that a step reads before it writes it belongs here; the particle
  // arrays come through for_each_array (the core's and the field registry's), allocated by
  // the constructor, which builds the
  // solver a checkpoint is restored into. Left out because every step rebuilds them before
  // reading them: the neighbour list's kernel values (the list itself is rebuilt from
  // x_at_build in read_state), the kernel-correction coefficients (except the fallback flags,
  // an output field), the stage timers, h_max_ (from h, which never changes).
  // tests/solver/state_test.cpp and tests/cases/resume_run.sh fail when something is missed.
  template <class Archive>
  void persist(Archive& ar) {
    p_.for_each_array([&ar](const auto& name, auto& a) { ar.fixed_array(fmt::format("solver.particles.{}", name), a); });
    persist_scalars(ar);
  }
  // What persist keeps besides the particle arrays (the same on every rank of a distributed run).
  template <class Archive>
  void persist_scalars(Archive& ar) {
    ar.value("solver.time", state_.time);
    ar.value("solver.dt", state_.dt);
    ar.value("solver.steps", state_.steps);
    ar.members("solver.reaction_force", state_.reactions, &TargetReaction::force);
    ar.members("solver.reaction_moment", state_.reactions, &TargetReaction::moment);
    ar.value("solver.max_penetration", state_.max_penetration);
    ar.value("solver.friction_power", state_.friction_power);
    ar.value("solver.plastic_work_step", state_.plastic_work_step);
    ledger_->persist(ar);
    // ---- neighbour-list state: counters and the like that carry between steps go here ----
    ar.value("solver.neighbours.builds_since_reorder", builds_since_reorder_);
  }

  void allocate_core() {
    std::size_t n = 0;
    for (const auto& b : cfg_.bodies) n += b.positions.size();
    total_particles_ = n;
    const std::vector<int> owner = initial_owners(n);
    auto& p = p_;
    p.allocate(static_cast<std::size_t>(std::count(owner.begin(), owner.end(), comm_.rank())));
    std::size_t i = 0, scene_index = 0;
    for (std::size_t b = 0; b < cfg_.bodies.size(); ++b) {
      const auto& body = cfg_.bodies[b];
      const Material& mat = cfg_.materials[static_cast<std::size_t>(body.material)];
      const std::size_t begin = i;
      for (std::size_t k = 0; k < body.positions.size(); ++k, ++scene_index) {
        if (owner[scene_index] != comm_.rank()) continue;
        p.x[i] = body.positions[k].template head<Dim>();
        p.x0[i] = p.x[i];
        p.v[i] = body.velocity.template head<Dim>();
        p.rho[i] = mat.density;
        p.m[i] = mat.density * body.volumes[k];
        p.spacing[i] = body.spacing;
        p.h[i] = body.h_over_spacing * body.spacing;
        p.body[i] = static_cast<int>(b);
        p.id[i] = static_cast<int>(scene_index);
        ++i;
      }
      p.bodies.push_back({begin, i, body.material});
    }
    h_max_ = comm_.max(p.h.empty() ? 0.0 : *std::max_element(p.h.begin(), p.h.end()));

    p.add_output("position", p.x);
    p.add_output("velocity", p.v);
    p.add_output("displacement", 3, [this](std::vector<double>& out) {
      out.assign(3 * p_.owned, 0.0);
      for (std::size_t i = 0; i < p_.owned; ++i)
        for (int d = 0; d < Dim; ++d) out[3 * i + d] = p_.x[i][d] - p_.x0[i][d];
    });
    p.add_output("body", 1, [this](std::vector<double>& out) {
      out.assign(p_.body.begin(), p_.body.begin() + static_cast<std::ptrdiff_t>(p_.owned));
    });
    // The particle's index in the scene: the same on any number of ranks, so that ParaView
    // (and a comparison of runs) can follow a particle through the frames.
    p.add_output("id", 1, [this](std::vector<double>& out) {
      out.assign(p_.id.begin(), p_.id.begin() + static_cast<std::ptrdiff_t>(p_.owned));
    });
    p.add_output("density", p.rho);
    p.add_output("pressure", p.p);
    p.add_output("von_mises", 1, [this](std::vector<double>& out) {
      out.resize(p_.owned);
      for (std::size_t i = 0; i < p_.owned; ++i) out[i] = von_mises(stress_matrix<Dim>(p_.S[i]));
    });
    p.add_output("stress", 9, [this](std::vector<double>& out) {  // total: S - p I
      out.resize(9 * p_.owned);
      for (std::size_t i = 0; i < p_.owned; ++i) {
        const Mat3 sigma = stress_matrix<Dim>(p_.S[i]) - p_.p[i] * Mat3::Identity();
        for (int k = 0; k < 9; ++k) out[9 * i + k] = sigma(k / 3, k % 3);
      }
    });
  }

  // The step, in order (the staggered leapfrog of integrator.cpp): v to the half step and
  // x to the end; the rates of rho and S from v^{n+1/2} at x^{n+1}; rho, S (and a predicted
  // e) to the end; the return map, the pressure and the forces at t^{n+1}; v to the end.
  // The core stages come first in their place of the step, the modules' after them, in the
  // modules' order (effects/table.hpp).
  void build_stages() {
    StagePlan<Dim> plan;
    for (auto& m : modules_) m->add_stages(plan);
    const auto* start = plan.step_start;
    const auto* drift_velocity = plan.drift_velocity;
    std::vector<Stage<Dim>> core;
    // The fields a joined part reads from neighbours, added to its stage's once each.
    const auto add_reads = [](std::vector<std::string>& reads, const std::vector<std::string>& more) {
      for (const auto& field : more)
        if (std::find(reads.begin(), reads.end(), field) == reads.end()) reads.push_back(field);
    };
    const auto add = [&core](StageInfo info, std::function<void()> run) {
      if (info.parts.empty()) info.parts = {info.name};
      core.push_back({std::move(info), std::move(run), 0.0});
    };
    add({"kick_drift", {}, Place::drift, false, {}},
        [this, drift_velocity] { kick_drift(p_, state_.dt, drift_velocity); });
    add({"neighbours", {}, Place::neighbours, true, {"x", "h"}}, [this] {
      if (halo_) halo_->update(std::vector<std::string>{"x"});
      if (p_.x_at_build.empty() || moved_beyond_half_skin()) {
        // What the passes and the refresh below make anew is freed before the reordering's
        // copies and the build's cell list are made: the pairs' kernel values and the
        // passes' scratch.
        release_until_next_step();
        if (halo_) halo_->drop();
        if (halo_ && builds_since_reorder_ >= reorder_every_) rebalance();
        if (builds_since_reorder_ >= reorder_every_) reorder_in_cell_order();
        p_.x_at_build.assign(p_.x.begin(), p_.x.begin() + static_cast<std::ptrdiff_t>(p_.owned));
        if (halo_) halo_->make(support_ * h_max_ + skin());
        rebuild_neighbours();
      }
      nl_.evaluate_kernel(p_.x, p_.h, cfg_.effects.kernel);
    });
    // Eqs (19)-(20): continuity and velocity gradient, one pair loop; the parts the modules
    // joined to it (the correction's coefficients, eqs (5)-(8), the boundary detection,
    // eq (25)) run for each particle just before its rates, in the same pass, named `rates`.
    StageInfo gradient{"velocity_gradient_continuity", {}, Place::rates, true, {"x", "v", "m", "rho"}};
    if (!plan.rates_parts.empty()) {
      gradient.name = "rates";
      gradient.parts = plan.rates_parts;
      gradient.parts.push_back("velocity_gradient_continuity");
      add_reads(gradient.neighbour_reads, plan.rates_reads);
    }
    const std::optional<BoundaryPart> boundary = plan.rates_boundary;
    if (plan.rates_correction) {
      const double limit = *plan.rates_correction;
      add(gradient, [this, limit, boundary] {
        kernel_correction_and_rates(p_, nl_, limit, rk_, boundary ? &*boundary : nullptr);
      });
    } else {
      add(gradient, [this, boundary] {
        velocity_gradient_and_continuity(p_, PlainKernel<Dim>{nl_}, boundary ? &*boundary : nullptr);
      });
    }
    add({"stress_rate", {}, Place::rates, true, {}}, [this] { stress_rate(p_, cfg_.materials); });
    // At start (dt = 0) this only records the step's start values for the energy equation.
    add({"advance_state", {}, Place::advance, true, {}}, [this, start] { advance_state(p_, state_.dt, start); });
    add({"equation_of_state", {}, Place::pressure, true, {}}, [this] { update_pressure(p_, cfg_.materials); });
    // The force with the parts the modules joined, in one pass over the pairs, named
    // pair_forces when it runs more than the force: the plain kernel's (pair_forces.cpp), or
    // the consistent one (momentum.cpp), which reads j's correction coefficients too (gt_ji is
    // j's corrected gradient) and carries the viscosity only.
    const bool consistent = consistent_momentum(cfg_);
    StageInfo info{"momentum", {"momentum"}, Place::forces, true, {"x", "m", "rho", "p", "S"}};
    if (consistent) info.neighbour_reads.push_back("correction");
    for (const auto& part : plan.pair_parts) info.parts.push_back(part);
    add_reads(info.neighbour_reads, plan.pair_reads);
    if (info.parts.size() > 1) info.name = "pair_forces";
    PlainPairTerms<Dim> terms = plan.pair;
    if (consistent) {
      add(info, [this, terms] { momentum_consistent(p_, nl_, rk_, terms); });
    } else {
      terms.momentum = true;
      add(info, [this, terms] { plain_pair_terms(p_, nl_, terms); });
    }
    add({"kick", {}, Place::kick, false, {}}, [this, start] { kick(p_, state_.dt, start); });
    add({"energy_balance", {}, Place::ledger, false, {}},
        [this] { ledger_->update(state_.dt, state_.friction_power, state_.plastic_work_step); });
    add({"time_step", {}, Place::time_step, false, {}}, [this] {
      state_.time = time_after_step(cfg_.time, state_.time, state_.steps, state_.dt);
      ++state_.steps;
      choose_time_step();
    });
    stages_ = std::move(core);
    for (auto& s : plan.stages) stages_.push_back(std::move(s));
    std::stable_sort(stages_.begin(), stages_.end(),
                     [](const Stage<Dim>& a, const Stage<Dim>& b) { return a.info.place < b.info.place; });
    // Distributed: the ghosts get the fields a stage reads from neighbours before it runs
    // (the neighbour stage sends the positions itself, before it decides on a build).
    if (halo_)
      for (auto& s : stages_)
        if (!s.info.neighbour_reads.empty() && s.info.name != "neighbours")
          s.run = [this, reads = s.info.neighbour_reads, run = std::move(s.run)] {
            halo_->update(reads);
            run();
          };
  }

  // ---- distributed runs (parallel/halo.hpp) -----------------------------------------------
  // A checkpoint of a distributed run holds what one process's does, the particle arrays of
  // all ranks gathered on rank 0 in the scene's order: any number of ranks (or one process)
  // can resume it, and a distributed run resumes one process's. Every rank calls this; `out`
  // writes the file on rank 0 only (elsewhere it is never finished).
  void write_distributed(output::CheckpointWriter& out) {
    parallel::Bytes ids;
    parallel::append(ids, p_.id.data(), p_.owned);
    const std::vector<parallel::Bytes> all_ids = comm_.gather(ids);
    std::vector<std::vector<int>> id_of(all_ids.size());
    for (std::size_t r = 0; r < all_ids.size(); ++r) {
      id_of[r].resize(all_ids[r].size() / sizeof(int));
      parallel::Reader(all_ids[r]).read(id_of[r].data(), id_of[r].size());
    }
    const auto gather = [&](const std::string& entry, const auto& a) {
      using T = typename std::decay_t<decltype(a)>::value_type;
      if (a.size() < p_.owned)
        throw std::logic_error(fmt::format("checkpoint: '{}' has {} values for {} particles", entry, a.size(), p_.owned));
      parallel::Bytes mine;
      parallel::append(mine, a.data(), p_.owned);
      const std::vector<parallel::Bytes> all = comm_.gather(mine);
      if (!comm_.root()) return;
      std::vector<T> full(total_particles_);
      for (std::size_t r = 0; r < all.size(); ++r) {
        std::vector<T> part(id_of[r].size());
        parallel::Reader(all[r]).read(part.data(), part.size());
        for (std::size_t k = 0; k < part.size(); ++k) full[static_cast<std::size_t>(id_of[r][k])] = part[k];
      }
      out.fixed_array(entry, full);
    };
    p_.for_each_array([&](const auto& name, auto& a) { gather(fmt::format("solver.particles.{}", name), a); });
    // The correction's fallback flags, an output field its module keeps outside the particle
    // arrays: in the same order, so that one process resumes the file as well.
    if (cfg_.effects.correction) gather(correction_fallback_entry, rk_.fallback);
    if (!comm_.root()) return;
    persist_scalars(out);
    for (const auto& m : modules_) m->save(out);
  }

  // Every rank reads the whole checkpoint and keeps the particles a partition of their saved
  // positions gives it; the ghosts and the list are then made from the positions at the last
  // build, as after any build.
  void read_distributed(output::CheckpointReader& in) {
    halo_->drop();
    const std::size_t n = total_particles_;
    using Vec = typename Particles<Dim>::Vec;
    std::vector<Vec> x(n);
    std::vector<int> id(n), body(n);
    in.fixed_array("solver.particles.x", x);
    in.fixed_array("solver.particles.id", id);
    in.fixed_array("solver.particles.body", body);
    std::vector<Vec3> at(n, Vec3::Zero());
    for (std::size_t k = 0; k < n; ++k) at[k] = embed_point(x[k]);
    const std::vector<int> owner = owners_of(at);
    std::vector<std::size_t> mine;
    for (std::size_t k = 0; k < n; ++k)
      if (owner[k] == comm_.rank()) mine.push_back(k);
    std::sort(mine.begin(), mine.end(), [&](std::size_t a, std::size_t b) {
      return body[a] != body[b] ? body[a] < body[b] : id[a] < id[b];
    });
    p_.for_each_array([&](const auto& name, auto& a) {
      using T = typename std::decay_t<decltype(a)>::value_type;
      const auto keep = [&](const std::vector<T>& full) {
        a.resize(mine.size());
        for (std::size_t q = 0; q < mine.size(); ++q) a[q] = full[mine[q]];
      };
      if constexpr (std::is_same_v<T, Vec>) {
        if (std::string_view(name) == "x") return keep(x);
      }
      if constexpr (std::is_same_v<T, int>) {
        if (std::string_view(name) == "id") return keep(id);
        if (std::string_view(name) == "body") return keep(body);
      }
      std::vector<T> full(n);
      in.fixed_array(fmt::format("solver.particles.{}", name), full);
      keep(full);
    });
    if (cfg_.effects.correction) {
      std::vector<char> full(n);
      in.fixed_array(correction_fallback_entry, full);
      rk_.fallback.resize(mine.size());
      for (std::size_t q = 0; q < mine.size(); ++q) rk_.fallback[q] = full[mine[q]];
    }
    p_.owned = mine.size();
    p_.set_body_ranges();
    persist_scalars(in);
    for (auto& m : modules_) m->load(in);
    const int builds = builds_since_reorder_;
    halo_->make(support_ * h_max_ + skin());
    rebuild_neighbours();
    builds_since_reorder_ = builds;
  }

  // The rank of each of the scene's n particles: Zoltan's partition of their positions, each
  // rank partitioning a slice of the scene's order (one process: all its own).
  std::vector<int> initial_owners(std::size_t n) const {
    if (!comm_.distributed()) return std::vector<int>(n, 0);
    std::vector<Vec3> at;
    at.reserve(n);
    for (const auto& body : cfg_.bodies) at.insert(at.end(), body.positions.begin(), body.positions.end());
    return owners_of(at);
  }
  // The rank of each of the points (every rank passes all of them, in one order): each rank
  // hands Zoltan a slice, and the slices' answers are shared.
  std::vector<int> owners_of(const std::vector<Vec3>& at) const {
    const std::size_t n = at.size();
    const auto ranks = static_cast<std::size_t>(comm_.size()), r = static_cast<std::size_t>(comm_.rank());
    const std::size_t begin = n * r / ranks, end = n * (r + 1) / ranks;
    std::vector<double> xyz;
    std::vector<std::uint32_t> gid;
    for (std::size_t k = begin; k < end; ++k) {
      xyz.insert(xyz.end(), {at[k].x(), at[k].y(), at[k].z()});
      gid.push_back(static_cast<std::uint32_t>(k));
    }
    const std::vector<int> mine = parallel::partition(comm_, xyz, gid);
    parallel::Bytes packed;
    parallel::append(packed, mine.data(), mine.size());
    std::vector<int> owner;
    for (const auto& part : comm_.all_gather(packed)) {
      std::vector<int> some(part.size() / sizeof(int));
      parallel::Reader(part).read(some.data(), some.size());
      owner.insert(owner.end(), some.begin(), some.end());
    }
    return owner;
  }

  // Moves particles between ranks when the most loaded one has more than 10 % over the mean:
  // a partition of the current positions weighted by each particle's pairs (the work of
  // the pair loops), with the owned particles only (no ghosts). Called before a build, so
  // the pairs are those of the last list.
  void rebalance() {
    if (nl_.offset.size() != p_.owned + 1) return;  // no list yet
    // Each particle's pairs at the last evaluation; in a list that does not store them, its
    // candidates (about 1.3x as many for every particle: evaluating the pairs here would read
    // the ghosts the halo has just dropped).
    std::vector<std::uint32_t> count(p_.owned);
    for (std::size_t i = 0; i < p_.owned; ++i)
      count[i] = nl_.store_pairs ? nl_.count[i] : static_cast<std::uint32_t>(nl_.offset[i + 1] - nl_.offset[i]);
    double pairs = static_cast<double>(p_.owned);
    for (const auto c : count) pairs += static_cast<double>(c);
    const double mean = comm_.sum(pairs) / comm_.size();
    if (!(comm_.max(pairs) > 1.1 * mean)) return;
    std::vector<double> xyz;
    std::vector<std::uint32_t> gid;
    std::vector<float> weight;
    for (std::size_t i = 0; i < p_.owned; ++i) {
      const Vec3 x = embed_point(p_.x[i]);
      xyz.insert(xyz.end(), {x.x(), x.y(), x.z()});
      gid.push_back(static_cast<std::uint32_t>(p_.id[i]));
      weight.push_back(static_cast<float>(count[i] + 1));
    }
    halo_->migrate(parallel::partition(comm_, xyz, gid, weight));
    ++rebalances_;
  }
  static Vec3 embed_point(const typename Particles<Dim>::Vec& x) {
    Vec3 out = Vec3::Zero();
    out.template head<Dim>() = x;
    return out;
  }

  // id_order_[place] = the owned particle whose id comes at that place.
  void order_by_id() const {
    if (id_order_.size() != p_.owned) id_order_.resize(p_.owned);
    if (!comm_.distributed()) {  // the ids are 0 .. n-1: each particle's place is its id
      for (std::size_t i = 0; i < p_.owned; ++i) id_order_[static_cast<std::size_t>(p_.id[i])] = static_cast<std::uint32_t>(i);
    } else {
      std::iota(id_order_.begin(), id_order_.end(), std::uint32_t{0});
      std::sort(id_order_.begin(), id_order_.end(), [this](std::uint32_t a, std::uint32_t b) { return p_.id[a] < p_.id[b]; });
    }
  }
  // Output field k of the owned particles in id_order_'s order into `out`, through `stored`
  // (the field as the particles are stored).
  void fill_owned(std::size_t k, std::vector<double>& stored, std::vector<double>& out) const {
    const auto c = static_cast<std::size_t>(p_.outputs[k].components);
    p_.outputs[k].fill(stored);
    out.resize(p_.owned * c);
    for (std::size_t to = 0; to < p_.owned; ++to) {
      const std::size_t from = std::size_t{id_order_[to]} * c;
      for (std::size_t q = 0; q < c; ++q) out[to * c + q] = stored[from + q];
    }
  }

  // The output fields of all ranks, in the scene's order, on rank 0.
  std::vector<FieldView> gathered_fields() const {
    parallel::Bytes mine;
    parallel::append(mine, p_.id.data(), p_.owned);
    for (const auto& out : p_.outputs) {
      out.fill(stored_order_);
      const std::size_t values = p_.owned * static_cast<std::size_t>(out.components);
      if (stored_order_.size() < values)
        throw std::logic_error(fmt::format("output field '{}' has {} values for {} particles", out.name,
                                           stored_order_.size(), p_.owned));
      parallel::append(mine, stored_order_.data(), values);  // the owned particles' (not the ghosts')
    }
    const std::vector<parallel::Bytes> all = comm_.gather(mine);
    scratch_.assign(p_.outputs.size(), {});
    std::vector<FieldView> views;
    for (std::size_t k = 0; k < p_.outputs.size(); ++k)
      if (comm_.root()) scratch_[k].assign(total_particles_ * static_cast<std::size_t>(p_.outputs[k].components), 0.0);
    std::vector<int> ids;
    std::vector<double> values;
    for (std::size_t r = 0; r < all.size(); ++r) {
      parallel::Reader in(all[r]);
      std::size_t count = all[r].size();  // the ids first, then each field's values
      std::size_t per_particle = sizeof(int);
      for (const auto& out : p_.outputs) per_particle += sizeof(double) * static_cast<std::size_t>(out.components);
      count /= per_particle;
      ids.resize(count);
      in.read(ids.data(), count);
      for (std::size_t k = 0; k < p_.outputs.size(); ++k) {
        const auto c = static_cast<std::size_t>(p_.outputs[k].components);
        values.resize(count * c);
        in.read(values.data(), values.size());
        for (std::size_t i = 0; i < count; ++i)
          for (std::size_t q = 0; q < c; ++q) scratch_[k][static_cast<std::size_t>(ids[i]) * c + q] = values[i * c + q];
      }
    }
    for (std::size_t k = 0; k < p_.outputs.size(); ++k)
      views.push_back({p_.outputs[k].name, p_.outputs[k].components, scratch_[k]});
    return views;
  }

  // ---- neighbour list and particle order (neighbour_search.hpp) -----------------------
  double skin() const { return skin_over_h_ * h_max_; }

  // The list from the positions at the last build: a restart that restores the particle
  // arrays and builds_since_reorder_ calls this to continue with the identical list.
  void rebuild_neighbours() {
    ++neighbour_builds_;
    if (!comm_.distributed()) {
      nl_.build(p_.x_at_build, p_.h, p_.owned, support_, skin(), {p_.id});
    } else {
      // The grid of the whole scene, so that every rank orders the neighbours alike.
      using List = NeighbourList<Dim>;
      typename List::Extent e = List::extent_of(std::span(p_.x_at_build).first(p_.owned), std::span(p_.h).first(p_.owned));
      if (p_.owned == 0) {  // a rank without particles adds nothing to the box
        e.lo.setConstant(std::numeric_limits<double>::infinity());
        e.hi.setConstant(-std::numeric_limits<double>::infinity());
      }
      comm_.min(std::span<double>(e.lo.data(), Dim));
      comm_.max(std::span<double>(e.hi.data(), Dim));
      e.h_max = comm_.max(e.h_max);
      e.count = total_particles_;
      nl_.build(p_.x_at_build, p_.h, p_.owned, support_, skin(), {p_.id, &e});
    }
    ++builds_since_reorder_;
  }

  // Whether some particle has moved more than half the skin since the last build, so that a
  // pair now within support may be missing from the candidates.
  bool moved_beyond_half_skin() const {
    double largest = 0.0;
#pragma omp parallel for schedule(static) reduction(max : largest) if (threaded(p_.owned))
    for (std::size_t i = 0; i < p_.owned; ++i)
      largest = std::max(largest, (p_.x[i] - p_.x_at_build[i]).squaredNorm());
    const double half = 0.5 * skin();
    return comm_.max(largest) > half * half;
  }

  // Sorts the particles of each body in cell order (neighbours in space become neighbours in
  // memory), permuting every registered array together. Bodies keep their ranges, so the
  // per-body models still apply to one contiguous range each.
  void reorder_in_cell_order() {
    builds_since_reorder_ = 0;
    const std::size_t n = p_.owned;
    if (n == 0 || p_.size() != n) return;  // a distributed run drops its ghosts first
    const std::vector<std::uint32_t> order = nl_.cell_order(p_.x, p_.h, support_, skin(), {p_.id});
    std::vector<std::size_t> fill(p_.bodies.size());
    for (std::size_t b = 0; b < p_.bodies.size(); ++b) fill[b] = p_.bodies[b].begin;
    std::vector<std::uint32_t> from(n);  // new index -> old index
    for (const std::uint32_t i : order) from[fill[static_cast<std::size_t>(p_.body[i])]++] = i;
    p_.for_each_array([&](const auto&, auto& array) {
      if (array.size() != n) return;  // x_at_build before the first build
      auto old = array;
      for (std::size_t i = 0; i < n; ++i) array[i] = old[from[i]];
    });
  }

  void choose_time_step() {
    double wanted = 0.0;
    if (cfg_.time.fixed_dt) {
      wanted = *cfg_.time.fixed_dt;
    } else {
      const PenaltyContact* contact = cfg_.effects.contact ? &*cfg_.effects.contact : nullptr;
      wanted = comm_.min(stable_time_step(p_, cfg_.materials, cfg_.time.cfl, contact,
                                          p_.fields.template find<double>("mass_scale")));
    }
    state_.dt = next_step_length(cfg_.time, state_.time, state_.steps, wanted);  // lands on end_time exactly
    if (!(state_.dt > 0.0) || !std::isfinite(state_.dt))
      throw std::runtime_error(fmt::format("time step {} at t = {} s: the state is no longer finite",
                                           state_.dt, state_.time));
  }

  SimulationConfig cfg_;
  const parallel::Comm& comm_;
  std::size_t total_particles_ = 0;  // on all ranks
  Particles<Dim> p_;
  NeighbourList<Dim> nl_;
  CorrectionCoefficients<Dim> rk_;
  StepState<Dim> state_;
  std::vector<std::unique_ptr<Effect<Dim>>> modules_;
  std::unique_ptr<EnergyLedger<Dim>> ledger_;
  std::vector<Stage<Dim>> stages_;
  std::unique_ptr<parallel::Halo<Dim>> halo_;  // distributed runs only
  std::size_t rebalances_ = 0;
  bool timing_ = false;
  static constexpr const char* correction_fallback_entry = "solver.correction_fallback";  // effects/correction.cpp
  static constexpr double support_ =
      std::max(CubicSplineKernel<Dim>::support, WendlandC2Kernel<Dim>::support);
  mutable std::vector<std::vector<double>> scratch_;  // fields()'s and owned_fields()' values
  mutable std::vector<double> stored_order_;  // a field before it is put in scene order
  mutable std::vector<std::uint32_t> id_order_;  // the owned particles by id
  // The Verlet skin in units of the largest h: larger means fewer builds but more candidates
  // to test every step (the candidates grow as (1 + skin / (2 h))^Dim).
  static constexpr double skin_over_h_ = 0.2;
  // The particles are put back in cell order every this many list builds.
  static constexpr int reorder_every_ = 10;
  int builds_since_reorder_ = reorder_every_;  // the first build reorders
  std::int64_t neighbour_builds_ = 0;
  double h_max_ = 0;
};

}  // namespace

int Solver::stage_of(std::string_view part) const {
  const std::vector<StageInfo> all = stages();
  for (std::size_t k = 0; k < all.size(); ++k)
    if (all[k].name == part || std::find(all[k].parts.begin(), all[k].parts.end(), part) != all[k].parts.end())
      return static_cast<int>(k);
  return -1;
}

std::unique_ptr<Solver> Solver::create(SimulationConfig config) {
  check(config);
  if (config.dimension == 2) return std::make_unique<SphSolver<2>>(std::move(config));
  return std::make_unique<SphSolver<3>>(std::move(config));
}

}  // namespace anvil
