#include "anvil/run/run.hpp"

#include "anvil/effects/effect.hpp"
#include "anvil/exact_sum.hpp"
#include "anvil/output/atomic_file.hpp"
#include "anvil/output/frame_series.hpp"
#include "anvil/output/history.hpp"
#include "anvil/output/output_error.hpp"
#include "anvil/output/summary.hpp"
#include "anvil/parallel/comm.hpp"
#include "anvil/run/stability_guard.hpp"
#include "anvil/solver.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <chrono>
#include <limits>
#include <numeric>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>

namespace anvil::run {
namespace {

// The usual bound on kinetic over internal energy for a forming result to count as
// quasi-static (the inertia of the scaled mass does not carry the deformation).
constexpr double quasi_static_limit = 0.05;

const FieldView& field(const std::vector<FieldView>& fields, const std::string& name) {
  for (const auto& f : fields)
    if (f.name == name) return f;
  throw std::logic_error("the solver does not provide the field '" + name + "'");
}

std::vector<std::string> history_columns(const SimulationConfig& config) {
  std::vector<std::string> columns{"time", "step", "dt", "kinetic", "internal", "plastic_work",
                                   "viscous_dissipation", "contact_work", "friction_work",
                                   "energy_balance_error", "max_penetration"};
  if (config.effects.gravity) columns.push_back("body_force_work");
  if (config.effects.mass_scaling) columns.push_back("kinetic_to_internal");
  for (const auto& t : config.targets)
    for (const char* c : {"fx", "fy", "fz", "mx", "my", "mz"}) columns.push_back(t.name + "_" + c);
  return columns;
}

// Kinetic over internal energy, the measure of how quasi-static a run is; 0 while the
// internal energy is not yet positive.
double kinetic_to_internal(const EnergyBalance& e) { return e.internal > 0 ? e.kinetic / e.internal : 0.0; }

// Whether the bodies flow plastically, the process the quasi-static bound is about: in the
// elastic ramp after a tool touches, the kinetic energy of the loading wave is of the order
// of the (small) internal energy whatever the tool's speed, so the bound would always fire
// there. Once the plastic work is half the internal energy, the rest (elastic and heat) is
// the smaller part and the ramp is over. A scene without plasticity has no ramp to skip.
bool past_elastic_ramp(const SimulationConfig& config, const EnergyBalance& e) {
  return !any_plastic(config) || e.plastic_work >= 0.5 * e.internal;
}

// Whether some target that moves at time t pushes on a body.
bool a_tool_presses(const SimulationConfig& config, const std::vector<TargetReaction>& reactions, double t) {
  for (std::size_t k = 0; k < config.targets.size() && k < reactions.size(); ++k) {
    const geometry::Pose pose = config.targets[k].surface->pose(t);
    const bool moves = pose.linear_velocity.squaredNorm() > 0 || pose.angular_velocity.squaredNorm() > 0;
    if (moves && reactions[k].force.squaredNorm() > 0) return true;
  }
  return false;
}

std::vector<double> history_row(const SimulationConfig& config, const Solver& solver, double max_penetration) {
  const EnergyBalance e = solver.energy();
  std::vector<double> row{solver.time(),          static_cast<double>(solver.steps()),
                          solver.dt(),            e.kinetic,
                          e.internal,             e.plastic_work,
                          e.viscous_dissipation,  e.contact_work,
                          e.friction_work,        e.balance_error,
                          max_penetration};
  if (e.body_force_work) row.push_back(*e.body_force_work);
  if (config.effects.mass_scaling) row.push_back(kinetic_to_internal(e));
  for (const auto& r : solver.reactions()) {
    for (int d = 0; d < 3; ++d) row.push_back(r.force[d]);
    for (int d = 0; d < 3; ++d) row.push_back(r.moment[d]);
  }
  return row;
}

// Contact pressure on the targets' cells, for the .vtp frames. Each particle's normal contact
// force goes to the nearest target under it, shared out over that target's cells whose
// centre lies within twice the particle's spacing dx of the contact point and that face the
// same way (normals within 60 degrees), in proportion to area x (1 - d/(2 dx))^2: the
// particle's footprint, smoothed, so that cells finer than the particles all carry the pressure under them instead
// of some carrying a particle's whole force and their neighbours none. The cell under the
// contact point always takes part, with weight its area (a cell larger than the footprint
// takes most of the force, as it should). A cell's pressure is the force it received over its area, so the pressure integrates
// to the normal reaction exactly. 2-D areas are per unit depth.
class ContactPressure {
 public:
  ContactPressure(const std::vector<Target>& targets, double reach)
      : targets_(targets), reach_(reach > 0 ? reach : 1.0) {
    for (const auto& t : targets) {
      const geometry::SurfaceCells cells = t.surface->body_cells();
      Cells out;
      for (const auto& c : cells.cells) {
        double a = 0;
        Vec3 centre = Vec3::Zero(), normal = Vec3::Zero();
        if (c.size() == 2) {
          const Vec3 d = cells.vertices[c[1]] - cells.vertices[c[0]];
          a = d.norm();
          normal = Vec3(-d.y(), d.x(), 0.0);
        } else {
          for (std::size_t k = 1; k + 1 < c.size(); ++k)
            normal += 0.5 * (cells.vertices[c[k]] - cells.vertices[c[0]])
                                .cross(cells.vertices[c[k + 1]] - cells.vertices[c[0]]);
          a = normal.norm();
        }
        for (const auto v : c) centre += cells.vertices[v];
        centre /= static_cast<double>(c.size());
        out.area.push_back(a);
        out.centre.push_back(centre);
        out.normal.push_back(normal.norm() > 0 ? normal.normalized() : normal);
      }
      for (std::size_t c = 0; c < out.centre.size(); ++c) out.grid[key(out.centre[c])].push_back(c);
      cells_.push_back(std::move(out));
    }
    pressure_.resize(targets.size());
    data_.resize(targets.size());
  }

  std::span<const output::SurfaceData> compute(const SimulationConfig& config,
                                               const std::vector<FieldView>& fields, double time,
                                               double search_radius) {
    const FieldView* force = nullptr;
    const FieldView* position = nullptr;
    const FieldView* body = nullptr;
    for (const auto& f : fields) {
      if (f.name == "contact_force") force = &f;
      if (f.name == "position") position = &f;
      if (f.name == "body") body = &f;
    }
    for (std::size_t t = 0; t < targets_.size(); ++t) pressure_[t].assign(cells_[t].area.size(), 0.0);
    std::vector<geometry::Pose> poses;
    for (const auto& t : targets_) poses.push_back(t.surface->pose(time));
    std::vector<std::pair<std::size_t, double>> share;
    if (force && position && body) {
      const std::size_t n = position->values.size() / 3;
      for (std::size_t i = 0; i < n; ++i) {
        const Vec3 f(force->values[3 * i], force->values[3 * i + 1], force->values[3 * i + 2]);
        if (f.squaredNorm() == 0.0) continue;
        const Vec3 x(position->values[3 * i], position->values[3 * i + 1], position->values[3 * i + 2]);
        std::size_t best = 0;
        std::optional<geometry::SurfacePoint> nearest;
        for (std::size_t t = 0; t < targets_.size(); ++t) {
          auto hit = targets_[t].surface->closest(x, time, search_radius);
          if (hit && (!nearest || std::abs(hit->signed_distance) < std::abs(nearest->signed_distance))) {
            nearest = hit;
            best = t;
          }
        }
        const Cells& cells = cells_[best];
        if (!nearest || nearest->face < 0 || static_cast<std::size_t>(nearest->face) >= cells.area.size()) continue;
        const double fn = std::abs(f.dot(nearest->normal));
        // The footprint: twice the spacing, so that about a dozen particles share each cell.
        const double rho = 2 * config.bodies[static_cast<std::size_t>(body->values[i])].spacing;
        const Vec3 at = poses[best].to_body(nearest->point);
        const Vec3 n_body = poses[best].rotation.transpose() * nearest->normal;
        // The cell under the contact point takes part whatever the distance to its centre (a
        // cell larger than the footprint, whose centre lies beyond it, takes its share).
        const auto under = static_cast<std::size_t>(nearest->face);
        share.clear();
        share.emplace_back(under, cells.area[under]);
        double total = cells.area[under];
        const auto [cx, cy, cz] = key(at);
        const long span = static_cast<long>(std::ceil(rho / reach_));
        for (long ix = cx - span; ix <= cx + span; ++ix)
          for (long iy = cy - span; iy <= cy + span; ++iy)
            for (long iz = cz - span; iz <= cz + span; ++iz) {
              const auto it = cells.grid.find({ix, iy, iz});
              if (it == cells.grid.end()) continue;
              for (const std::size_t c : it->second) {
                const double d = (cells.centre[c] - at).norm();
                if (c == under || d >= rho || std::abs(cells.normal[c].dot(n_body)) < 0.5) continue;
                const double w = cells.area[c] * (1 - d / rho) * (1 - d / rho);
                share.emplace_back(c, w);
                total += w;
              }
            }
        if (total > 0) {
          std::sort(share.begin(), share.end());  // the same sums in any grid order
          for (const auto& [c, w] : share) pressure_[best][c] += fn * w / total;
        }
      }
    }
    for (std::size_t t = 0; t < targets_.size(); ++t)
      for (std::size_t c = 0; c < pressure_[t].size(); ++c)
        pressure_[t][c] = cells_[t].area[c] > 0 ? pressure_[t][c] / cells_[t].area[c] : 0.0;
    for (std::size_t t = 0; t < targets_.size(); ++t)
      data_[t].cell_fields = {FieldView{"contact_pressure", 1, pressure_[t]}};
    return data_;
  }

 private:
  using Key = std::array<long, 3>;
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      return std::hash<long>()(k[0] * 73856093L ^ k[1] * 19349663L ^ k[2] * 83492791L);
    }
  };
  struct Cells {
    std::vector<double> area;
    std::vector<Vec3> centre, normal;  // body frame
    std::unordered_map<Key, std::vector<std::size_t>, KeyHash> grid;  // centres by reach-sized box
  };
  Key key(const Vec3& x) const {
    return {static_cast<long>(std::floor(x.x() / reach_)), static_cast<long>(std::floor(x.y() / reach_)),
            static_cast<long>(std::floor(x.z() / reach_))};
  }
  const std::vector<Target>& targets_;
  double reach_;  // the grid's box: the largest body spacing
  std::vector<Cells> cells_;
  std::vector<std::vector<double>> pressure_;
  std::vector<output::SurfaceData> data_;
};

// Per body: bounding box and mean velocity, from the solver's output fields of this rank's
// particles (Solver::owned_fields) and those of every other rank; with mass scaling the mass
// added to its inertia (kg, sum of rho0 V_i (s_i - 1)) and that over the body's mass. The
// sums are exact: the same bits on any number of ranks. Every rank calls it.
nlohmann::json body_summary(const SimulationConfig& config, const std::vector<FieldView>& fields,
                            const parallel::Comm& comm) {
  const FieldView& x = field(fields, "position");
  const FieldView& v = field(fields, "velocity");
  const FieldView& body = field(fields, "body");
  const FieldView& id = field(fields, "id");
  const std::size_t bodies = config.bodies.size();
  std::vector<double> lo(3 * bodies, std::numeric_limits<double>::infinity());
  std::vector<double> hi(3 * bodies, -std::numeric_limits<double>::infinity());
  std::vector<ExactSum> velocity(3 * bodies), added(bodies), mass(bodies);
  std::vector<std::uint64_t> count(bodies, 0);
  const FieldView* scale = nullptr;
  for (const auto& f : fields)
    if (f.name == "mass_scale") scale = &f;
  std::vector<std::size_t> first(bodies, 0);  // the scene's particles are body by body
  if (scale)
    for (std::size_t b = 1; b < bodies; ++b) first[b] = first[b - 1] + config.bodies[b - 1].volumes.size();
  for (std::size_t i = 0; i < body.values.size(); ++i) {
    const auto b = static_cast<std::size_t>(body.values[i]);
    for (std::size_t d = 0; d < 3; ++d) {
      lo[3 * b + d] = std::min(lo[3 * b + d], x.values[3 * i + d]);
      hi[3 * b + d] = std::max(hi[3 * b + d], x.values[3 * i + d]);
      velocity[3 * b + d].add(v.values[3 * i + d]);
    }
    ++count[b];
    if (scale) {
      const double rho0 = config.materials[static_cast<std::size_t>(config.bodies[b].material)].density;
      const double volume = config.bodies[b].volumes.at(static_cast<std::size_t>(id.values[i]) - first[b]);
      mass[b].add(rho0 * volume);
      added[b].add(rho0 * volume * (scale->values[i] - 1.0));
    }
  }
  comm.min(lo);
  comm.max(hi);
  for (auto* sums : {&velocity, &added, &mass})
    for (ExactSum& s : *sums) s.add_over_ranks(comm);
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t b = 0; b < bodies; ++b) {
    const std::uint64_t n = comm.sum(count[b]);
    const auto mean = [&](std::size_t d) { return n ? velocity[3 * b + d].value() / static_cast<double>(n) : 0.0; };
    nlohmann::json& entry = out[config.bodies[b].name];
    entry = {{"particles", n},
             {"bbox_min", {lo[3 * b], lo[3 * b + 1], lo[3 * b + 2]}},
             {"bbox_max", {hi[3 * b], hi[3 * b + 1], hi[3 * b + 2]}},
             {"mean_velocity", {mean(0), mean(1), mean(2)}}};
    if (scale) {
      entry["added_mass"] = added[b].value();
      entry["added_mass_over_mass"] = mass[b].value() > 0 ? added[b].value() / mass[b].value() : 0.0;
    }
  }
  return out;
}

// The particles the targets' contact pressure comes from, those with a contact force, of
// every rank in the scene's order, on rank 0: their "position", "contact_force" and "body".
// Gathered so, the pressure has the same bits on any number of ranks.
class ContactParticles {
 public:
  ContactParticles(const std::vector<FieldView>& fields, const parallel::Comm& comm) {
    const FieldView* force = nullptr;
    for (const auto& f : fields)
      if (f.name == "contact_force") force = &f;
    if (!force) return;  // no contact: no pressure
    const FieldView& x = field(fields, "position");
    const FieldView& body = field(fields, "body");
    const FieldView& id = field(fields, "id");
    std::vector<double> mine;  // id, position, force, body per particle
    for (std::size_t i = 0; i < body.values.size(); ++i) {
      const double* f = &force->values[3 * i];
      if (f[0] == 0.0 && f[1] == 0.0 && f[2] == 0.0) continue;
      mine.insert(mine.end(), {id.values[i], x.values[3 * i], x.values[3 * i + 1], x.values[3 * i + 2], f[0], f[1],
                               f[2], body.values[i]});
    }
    constexpr std::size_t per = 8;
    std::vector<double> all;
    if (comm.distributed()) {
      parallel::Bytes bytes;
      parallel::append(bytes, mine.data(), mine.size());
      for (const parallel::Bytes& theirs : comm.gather(bytes)) {
        const std::size_t at = all.size();
        all.resize(at + theirs.size() / sizeof(double));
        parallel::Reader(theirs).read(all.data() + at, all.size() - at);
      }
    } else {
      all = std::move(mine);
    }
    const std::size_t n = all.size() / per;
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return all[per * a] < all[per * b]; });
    for (const std::size_t k : order) {
      const double* row = &all[per * k];
      position_.insert(position_.end(), row + 1, row + 4);
      force_.insert(force_.end(), row + 4, row + 7);
      body_.push_back(row[7]);
    }
    views_ = {{"position", 3, position_}, {"contact_force", 3, force_}, {"body", 1, body_}};
  }
  const std::vector<FieldView>& fields() const { return views_; }

 private:
  std::vector<double> position_, force_, body_;
  std::vector<FieldView> views_;
};

// Creates the output folder and writes the resolved scene into it. A new run removes the
// checkpoint an earlier run left there: it is not the state of the files this run writes.
void prepare_folder(const std::filesystem::path& dir, const scene::Scene& scene, bool resumed) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw output::OutputError(fmt::format("cannot create the output folder {}: {}; choose another with --out",
                                          dir.string(), ec.message()));
  output::write_file_atomically(dir / "scene.resolved.yaml", scene.resolved_yaml);
  if (resumed) return;
  std::filesystem::remove(checkpoint_path(dir), ec);
  if (ec)
    throw output::OutputError(fmt::format("cannot remove the earlier run's checkpoint {}: {}",
                                          checkpoint_path(dir).string(), ec.message()));
}

// The first multiple of `interval` later than `time`, as the output times are stepped.
double next_multiple(double interval, double time) {
  double next = interval;
  while (next <= time + 1e-12 * interval) next += interval;
  return next;
}

}  // namespace

SimulationConfig hand_over_particles(SimulationConfig& config) {
  const bool keep_volumes = config.effects.mass_scaling.has_value();
  std::vector<std::vector<Vec3>> positions;
  std::vector<std::vector<double>> volumes;
  for (auto& b : config.bodies) {
    positions.push_back(std::exchange(b.positions, {}));
    if (!keep_volumes) volumes.push_back(std::exchange(b.volumes, {}));
  }
  SimulationConfig solver = config;
  for (std::size_t k = 0; k < solver.bodies.size(); ++k) {
    solver.bodies[k].positions = std::move(positions[k]);
    if (!keep_volumes) solver.bodies[k].volumes = std::move(volumes[k]);
  }
  return solver;
}

RunResult run_scene(scene::Scene scene, const RunOptions& options) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  const auto wall = [&] { return std::chrono::duration<double>(clock::now() - start).count(); };
  const SimulationConfig& config = scene.config;
  // In a distributed run every rank steps and decides alike (the solver's figures are of all
  // ranks); rank 0 alone writes the files.
  const parallel::Comm& comm = parallel::world();
  const bool writer = comm.root();

  // A resumed run checks its checkpoint against the scene before it touches the folder.
  if (!options.resume && writer) prepare_folder(options.out_dir, scene, false);
  std::unique_ptr<Solver> solver = Solver::create(hand_over_particles(scene.config));
  LoopState loop;
  if (options.resume) {
    loop = read_checkpoint(options.out_dir, scene, *solver);
    if (options.on_resume && writer)
      options.on_resume({solver->time(), config.time.end_time, solver->steps(), solver->dt(), loop.wall_seconds});
    if (writer) {
      for (const auto& dir : {options.out_dir, options.out_dir / "frames"}) output::remove_stale_temporaries(dir);
      prepare_folder(options.out_dir, scene, true);
    }
  } else {
    loop.next_output = scene.output.interval;
    loop.first_dt = solver->dt();
  }
  if (config.effects.mass_scaling && options.on_note) {
    const nlohmann::json bodies = body_summary(config, solver->owned_fields(), comm);
    solver->release_field_views();
    if (writer)
      for (const auto& b : config.bodies)
      options.on_note(fmt::format("mass scaling to dt {:.3g} s: body '{}' +{:.4g} {} ({:.1f} % of its mass); first step {:.3g} s",
                                  config.effects.mass_scaling->target_dt, b.name, bodies[b.name]["added_mass"].get<double>(),
                                  config.dimension == 2 ? "kg per m of depth" : "kg",
                                  100 * bodies[b.name]["added_mass_over_mass"].get<double>(), solver->dt()));
  }
  // The frames and history rows written after the checkpoint are dropped here.
  std::optional<output::FrameSeries> series;
  std::optional<output::HistoryWriter> history;
  if (writer) {
    series.emplace(options.out_dir, config.targets, loop.frame_times, comm.distributed() ? comm.size() : 0);
    const auto history_path = options.out_dir / "history.csv";
    if (options.resume)
      history.emplace(output::HistoryWriter::resume(history_path, history_columns(config), loop.history_rows));
    else
      history.emplace(history_path, history_columns(config));
  }
  std::size_t frames_written = loop.frame_times.size();

  double min_spacing = std::numeric_limits<double>::infinity();
  for (const auto& b : config.bodies) min_spacing = std::min(min_spacing, b.spacing);

  double largest_spacing = 0;
  for (const auto& b : config.bodies) largest_spacing = std::max(largest_spacing, b.spacing);
  ContactPressure contact_pressure(config.targets, largest_spacing);
  double max_h = 0;
  for (const auto& b : config.bodies) max_h = std::max(max_h, b.spacing * b.h_over_spacing);
  const StabilityGuard guard(config, loop.first_dt);
  std::set<std::string> warned;  // the effects whose warning was printed
  const auto write_output = [&] {
    // The guard's and the frame's field copies take the room of the pairs and the passes'
    // scratch, which the next step makes anew.
    solver->release_until_next_step();
    guard.check(*solver);  // never a bad state into a file
    const auto fields = solver->owned_fields();
    const std::size_t frame = frames_written++;
    if (comm.distributed()) {
      // Each rank writes its piece; rank 0 lists them once all are on disk (a rank that
      // cannot write stops every rank before this point).
      output::FrameSeries::write_piece(options.out_dir, frame, comm.rank(), fields);
      comm.any(false);
    }
    const ContactParticles pressing(fields, comm);
    if (writer) {
      const auto pressure = contact_pressure.compute(config, pressing.fields(), solver->time(), 2 * max_h);
      if (comm.distributed())
        series->write_frame_of_pieces(solver->time(), fields, pressure);
      else
        series->write_frame(solver->time(), fields, pressure);
      history->append(history_row(config, *solver, loop.step_penetration));
    }
    solver->release_field_views();  // no copy of the fields stays resident between frames
    loop.step_penetration = 0;
    for (const std::string& w : solver->warnings())  // each effect's once, at its first frame
      if (warned.insert(w.substr(0, w.find(':'))).second && options.on_note && writer)
        options.on_note(fmt::format("warning: t = {:.4g} s: {}", solver->time(), w));
    if (config.effects.mass_scaling && a_tool_presses(config, solver->reactions(), solver->time()) &&
        past_elastic_ramp(config, solver->energy())) {
      const double ratio = kinetic_to_internal(solver->energy());
      if (ratio > quasi_static_limit && loop.max_kinetic_to_internal_pressing <= quasi_static_limit &&
          options.on_note && writer)
        options.on_note(fmt::format(
            "warning: t = {:.4g} s: the kinetic energy is {:.1f} % of the internal energy while a tool presses "
            "(above {:.0f} %: the result is not quasi-static); lower effects.mass_scaling.target_dt "
            "or the tool's speed",
            solver->time(), 100 * ratio, 100 * quasi_static_limit));
      loop.max_kinetic_to_internal_pressing = std::max(loop.max_kinetic_to_internal_pressing, ratio);
    }
  };

  const scene::CheckpointSettings& every = scene.output.checkpoint;
  const bool checkpoints = every.enabled();
  double next_checkpoint =
      every.interval ? next_multiple(*every.interval, solver->time()) : std::numeric_limits<double>::infinity();
  double last_checkpoint_wall = 0;
  std::size_t checkpoints_written = 0;
  const auto checkpoint_due = [&] {
    return solver->time() < config.time.end_time &&
           ((every.interval && solver->time() >= next_checkpoint - 1e-12 * *every.interval) ||
            (every.wall_interval && wall() - last_checkpoint_wall >= *every.wall_interval));
  };
  const auto save_checkpoint = [&] {
    solver->release_until_next_step();
    guard.check(*solver);  // never a bad state into a checkpoint either
    LoopState saved = loop;
    saved.wall_seconds += wall();
    saved.frame_times = series->frame_times();
    saved.history_rows = history->rows();
    run::write_checkpoint(options.out_dir, scene, options.invocation, *solver, saved);
    ++checkpoints_written;
    last_checkpoint_wall = wall();
    if (every.interval) next_checkpoint = next_multiple(*every.interval, solver->time());
  };

  if (!options.resume) write_output();
  const double end = config.time.end_time;
  const double interval = scene.output.interval;
  bool interrupted = false;
  double stepping_seconds = 0;  // of this part of the run: the steps alone, without output and setup
  std::string failure;
  // Frames land on the output times to within one step: a step is never shortened to hit
  // them exactly, which would change the physics with the output settings. Checkpoints
  // likewise: they save the state between two steps and change nothing.
  try {
    while (solver->time() < end) {
      // Every rank stops at the same step when any was asked to.
      if (options.stop && comm.any(options.stop->load())) {
        interrupted = true;
        break;
      }
      const auto step_start = clock::now();
      solver->step();
      stepping_seconds += std::chrono::duration<double>(clock::now() - step_start).count();
      if (guard.due(solver->steps())) {
        solver->release_scratch();  // the check's field copy takes its room (every tenth step)
        guard.check(*solver);
      }
      loop.step_penetration = std::max(loop.step_penetration, solver->max_penetration());
      loop.max_penetration = std::max(loop.max_penetration, solver->max_penetration());
      if (solver->time() >= loop.next_output - 1e-12 * interval || solver->time() >= end) {
        write_output();
        while (loop.next_output <= solver->time() + 1e-12 * interval) loop.next_output += interval;
      }
      if (checkpoints && checkpoint_due()) save_checkpoint();
      if (options.on_progress && writer)
        options.on_progress({solver->time(), end, solver->steps(), solver->dt(), loop.wall_seconds + wall()});
    }
    if (interrupted) {
      // The checkpoint first: a resumed run drops the extra frame below, which an
      // uninterrupted run does not have.
      if (checkpoints) save_checkpoint();
      // The same on every rank: the frame times are the output times the loop reached.
      if (comm.broadcast(writer && (series->frame_times().empty() || solver->time() > series->frame_times().back())
                             ? "yes" : "") == "yes")
        write_output();
    }
  } catch (const NumericalFailure& e) {
    failure = e.what();
  }

  RunResult result;
  result.steps = solver->steps();
  result.end_time = solver->time();
  result.wall_seconds = loop.wall_seconds + wall();  // earlier sessions of a resumed run included
  result.frames = writer ? series->frame_count() : frames_written;
  result.interrupted = interrupted;
  result.checkpoints = checkpoints_written;
  result.pvd = options.out_dir / "series.pvd";
  result.summary = options.out_dir / "summary.json";

  const EnergyBalance energy = solver->energy();
  std::vector<std::string> stages;
  for (const auto& s : solver->stages()) stages.push_back(s.name);
  nlohmann::json summary = {
      {"scene", scene.name},
      {"scene_file", scene.file.string()},
      {"dimension", config.dimension},
      {"particles", solver->particle_count()},
      {"steps", result.steps},
      {"end_time", result.end_time},
      {"interrupted", interrupted},
      {"failure", failure.empty() ? nlohmann::json() : nlohmann::json(failure)},
      {"wall_seconds", result.wall_seconds},
      {"stepping_wall_seconds", stepping_seconds},
      {"particle_steps_per_second",
       result.wall_seconds > 0
           ? static_cast<double>(solver->particle_count()) * static_cast<double>(result.steps) /
                 result.wall_seconds
           : 0.0},
      {"max_penetration", loop.max_penetration},
      {"max_penetration_over_spacing", loop.max_penetration / min_spacing},
      {"energy_balance_error", energy.balance_error},
      {"energy", energy},
      {"reactions", solver->reactions()},
      {"effects", solver->effects()},
      {"stages", stages},
      {"bodies", nlohmann::json::object()},
      {"frames", result.frames},
  };
  if (failure.empty()) {
    summary["bodies"] = body_summary(config, solver->owned_fields(), comm);
    solver->release_field_views();
  }
  if (comm.distributed()) {
    const Solver::Distribution d = solver->distribution();
    summary["distributed"] = {{"ranks", d.ranks},
                              {"threads_per_rank", omp_get_max_threads()},
                              {"particles_per_rank_min", d.min_particles},
                              {"particles_per_rank_max", d.max_particles},
                              {"halo_share", d.halo_share},
                              {"halo_bytes", d.halo_bytes},
                              {"messages", d.messages},
                              {"rebalances", d.rebalances},
                              {"communication_share", result.wall_seconds > 0 ? d.halo_seconds / result.wall_seconds : 0.0}};
  }
  if (config.time.tool_speed_scale != 1.0) summary["tool_speed_scale"] = config.time.tool_speed_scale;
  if (!config.store_pairs) summary["low_memory"] = true;  // --low-memory: the same results, less memory
  if (config.effects.mass_scaling)
    summary["quasi_static"] = {{"max_kinetic_to_internal_while_pressing", loop.max_kinetic_to_internal_pressing},
                               {"limit", quasi_static_limit}};
  if (!failure.empty()) {
    // The solver's state is not finite: the summary keeps only what is.
    for (const char* key : {"energy", "reactions", "energy_balance_error"}) summary.erase(key);
    if (writer) output::write_json(result.summary, summary);
    throw NumericalFailure(failure);
  }
  if (writer) output::write_json(result.summary, summary);
  return result;
}

}  // namespace anvil::run
