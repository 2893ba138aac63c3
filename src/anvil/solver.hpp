#pragma once
// The solver as the rest of the program sees it: built once from a validated configuration,
// advanced one step at a time, and read for output. The dimension (2 or 3) is a template
// parameter inside; this interface hides it.

#include "anvil/config.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace anvil {

namespace output {
class CheckpointWriter;
class CheckpointReader;
}  // namespace output

// Energies since the start, J (2-D: J per metre of depth). The balance error is
// |E_now - E_0 - W_contact + dissipated...| relative to the initial total, as the solver
// documents in its implementation.
struct EnergyBalance {
  double kinetic = 0;
  double internal = 0;           // elastic + thermal (the energy equation's e)
  double plastic_work = 0;       // part of internal, reported separately
  double viscous_dissipation = 0;
  double contact_work = 0;       // work done on the bodies by the rigid targets
  double friction_work = 0;
  std::optional<double> body_force_work;  // work of the body forces (gravity), with them on
  double balance_error = 0;      // relative
};

struct TargetReaction {
  std::string name;
  Vec3 force = Vec3::Zero();   // N, on the target (minus the sum of contact forces)
  Vec3 moment = Vec3::Zero();  // N m, about the target's current origin
};

// A named per-particle field for output: `components` doubles per particle, contiguous.
struct FieldView {
  std::string name;
  int components;
  std::span<const double> values;
};

// The places of the step (the staggered leapfrog of integrator.cpp), in order. Stages of
// the same place run in the modules' order (the ORDER column of effects/table.hpp).
enum class Place {
  drift,              // v to the half step, x to the end
  neighbours,         // the neighbour list and kernel values at x^{n+1}
  rates,              // velocity gradient and continuity (with the kernel correction and the
                      // boundary detection in the same pass), stress rate
  advance,            // rho, S (and a predicted e) to the end
  constitutive,       // return map, heating
  pressure,           // equation of state
  forces,             // the pair forces, then the other forces on the particles
  contact,            // penalty contact
  inertia,            // the accelerations of scaled masses (mass scaling)
  drift_velocity,     // velocity corrections used by the next drift
  kick,               // v to the end
  ledger,             // the energy ledger
  time_step,          // time, step count, the next dt
};

// What a stage runs: its name, the effects' parts it covers (one, or several for a fused
// pass), where it runs, whether it belongs to the rate evaluation (also run once at the
// start, with dt = 0), and the fields it reads from neighbours j.
struct StageInfo {
  std::string name;
  std::vector<std::string> parts;
  Place place = Place::forces;
  bool evaluation = true;
  std::vector<std::string> neighbour_reads;
};

class Solver {
 public:
  virtual ~Solver() = default;
  // The solver keeps its own configuration: a caller that needs the scene's particle clouds
  // no more moves it in, so that they are not held twice while the solver is set up.
  static std::unique_ptr<Solver> create(SimulationConfig config);

  virtual void step() = 0;  // one explicit time step
  virtual double time() const = 0;
  virtual double dt() const = 0;  // the step the next step() will take
  virtual std::int64_t steps() const = 0;
  // Neighbour-list builds this solver has made (its first, and a restart's, included).
  virtual std::int64_t neighbour_builds() const = 0;
  virtual std::size_t particle_count() const = 0;
  // The stages the step runs, in order ("kick_drift", "neighbours", "rates", ...), each with
  // the parts it runs (one, or several for a fused pass: "rates" runs kernel_correction,
  // boundary_detection and velocity_gradient_continuity, "pair_forces" momentum,
  // artificial_viscosity, energy_equation) and the fields it reads from neighbours.
  virtual std::vector<StageInfo> stages() const = 0;
  // The position in stages() of the stage that runs `part` (a stage's name or one of its
  // parts), or -1 if none does.
  int stage_of(std::string_view part) const;
  bool runs(std::string_view part) const { return stage_of(part) >= 0; }
  // The effects' modules that run, in their order (effects/table.hpp).
  virtual std::vector<std::string> effects() const = 0;
  // The names of every per-particle array the solver holds (the field registry): the
  // core's and those the modules that run registered.
  virtual std::vector<std::string> particle_fields() const = 0;
  // CPU time of all threads spent in each stage (in the order of stages()) since timing was
  // turned on, for benchmarks and profiles. Off by default: a step then pays one test of a flag.
  virtual void time_stages(bool on) = 0;
  virtual std::vector<std::pair<std::string, double>> stage_seconds() const = 0;

  // Fields for output, each a view valid until the next step() (the solver may fill
  // scratch arrays for fields it stores differently, e.g. 2-D vectors as 3 components): always
  // "position" (3 components, z = 0 in 2-D), "velocity" (3), "displacement" (3),
  // "body" (1), "id" (1: the particle's index in the scene), "density", "pressure",
  // "von_mises", "stress" (9), and those of the effects that run ("plastic_strain",
  // "temperature", "boundary", "contact_force", "penetration", ...). Every particle in the
  // scene's order; in a distributed run gathered on rank 0 (empty elsewhere), so meant for
  // tests and small runs: the run's output uses owned_fields().
  virtual std::vector<FieldView> fields() const = 0;
  // The same fields of this rank's particles only, in the order of their ids (one process:
  // every particle, as fields()).
  virtual std::vector<FieldView> owned_fields() const = 0;
  // The fields of owned_fields() (those named in `names`, or all when it is empty) one at a
  // time, in its order of fields but with the particles in the order they are stored (which
  // changes as the solver reorders them; the "id" field tells which of the scene's particles
  // each is), each put in one buffer (freed on return) just before `visit` sees it and valid
  // during that call only: for checks that read one field at a time, holding one field's
  // copy instead of every field's and none put in id order.
  virtual void visit_stored_fields(const std::function<void(const FieldView&)>& visit,
                                   std::span<const std::string> names = {}) const = 0;
  // Frees what the views of fields() and owned_fields() point into (they are then invalid):
  // a run calls it once a frame is written, so that no copy of the output fields stays
  // resident between frames.
  virtual void release_field_views() const = 0;
  // Frees what the next step computes anew before it reads it (the neighbour pairs within
  // support and their kernel values, with --low-memory not stored; the passes' scratch,
  // Particles::Scratch): a run
  // calls it before it writes a frame or a checkpoint, whose copies of the fields then take
  // that room instead of adding to the run's peak.
  virtual void release_until_next_step() = 0;
  // Frees the passes' scratch alone (Particles::Scratch), which the next step fills anew:
  // the state guard's field copy takes its room.
  virtual void release_scratch() = 0;

  // Bytes the solver holds between steps, by part, for the memory figures of the benchmarks:
  // "particle arrays" (every per-particle array, core and effects),
  // "neighbour pair slots" (candidate, neighbour, W and dW/dr/r per slot), "neighbour list,
  // other" (offsets, counts, the cell list), "output scratch" (fields put in scene order for
  // a frame), then what the effects' modules hold outside the registry ("kernel correction":
  // its coefficients, when it runs). Arrays a pass allocates and frees within the step are
  // not counted: they are the rest of the process's peak.
  virtual std::vector<std::pair<std::string, std::size_t>> memory_use() const = 0;

  // The warnings of the effects' modules about the last evaluation (Effect::warning), in
  // the modules' order; empty when none has one. The run prints each the first time.
  virtual std::vector<std::string> warnings() const = 0;

  // How a distributed run shares the particles (every rank calls it; one process: one rank
  // with all of them): particles per rank, the ghosts over the owned particles (the halo
  // share), the bytes and messages the ranks sent each other (ghosts and migration), and how
  // often the particles were re-partitioned.
  struct Distribution {
    int ranks = 1;
    std::size_t min_particles = 0, max_particles = 0;
    double halo_share = 0;
    std::uint64_t halo_bytes = 0, messages = 0;
    std::size_t rebalances = 0;
    double halo_seconds = 0;  // wall time in the halo's messages, on the rank with the most
  };
  virtual Distribution distribution() const = 0;

  virtual EnergyBalance energy() const = 0;
  virtual std::vector<TargetReaction> reactions() const = 0;
  virtual double max_penetration() const = 0;  // m, over all particles, this step

  // Checkpoints (output/checkpoint_file.hpp), entries named "solver.*". write_state saves
  // everything that carries from one step to the next; read_state, on a solver created from
  // the same configuration, restores it, and stepping on then gives bit for bit what the
  // saved solver would have given with the same number of threads. A checkpoint of another
  // configuration or version is refused (CheckpointError) rather than half read.
  virtual void write_state(output::CheckpointWriter& out) const = 0;
  virtual void read_state(output::CheckpointReader& in) = 0;
};

}  // namespace anvil
