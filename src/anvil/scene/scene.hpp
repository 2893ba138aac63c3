#pragma once
// A scene file (YAML) read into a validated SimulationConfig. Reading happens in two
// phases: every key is parsed and checked first and all problems are reported together
// (InputError) before anything is allocated; only then are particles generated and
// meshes imported. cases/README.md documents every key.

#include "anvil/config.hpp"
#include "anvil/scene/strict_yaml.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace anvil::scene {

// When a run saves its state for `anvil run --resume` (run/checkpoint.hpp). Both empty:
// no checkpoint is ever written.
struct CheckpointSettings {
  std::optional<double> interval;       // simulated seconds between checkpoints
  std::optional<double> wall_interval;  // wall-clock seconds between checkpoints
  bool enabled() const { return interval || wall_interval; }
};

struct OutputSettings {
  double interval;  // simulated seconds between frames
  CheckpointSettings checkpoint;
};

struct Scene {
  std::filesystem::path file;
  std::string name;
  SimulationConfig config;
  OutputSettings output;
  std::string resolved_yaml;         // the scene with every default filled in
  // A hash of resolved_yaml without output.checkpoint: a checkpoint resumes only the scene it
  // was written for, and how often checkpoints are written changes no result.
  std::uint64_t hash = 0;
  std::vector<std::string> reports;  // one line per body and target: what was built
};

// Command-line values that take precedence over the file's.
struct Overrides {
  std::optional<double> end_time;
  // Multiplies every body's particle spacing (2: twice as coarse), for quick versions of a
  // scene and resolution studies. The smoothing length follows (h/spacing is kept).
  double spacing_factor = 1.0;
  // output.checkpoint.interval and .wall_interval.
  std::optional<double> checkpoint_interval{};
  std::optional<double> checkpoint_wall_interval{};
  // A body that would have more particles is refused before any is placed (a spacing typed
  // in the wrong unit); a fuzzer lowers it to stay within its memory limit.
  double max_particles = 1e9;
  // --low-memory: SimulationConfig::store_pairs off. Not part of what a checkpoint
  // remembers: it changes no result, so a run may resume with or without it.
  bool low_memory = false;
};

// What a scene will hold, from its keys alone: every key parsed and checked as by
// load_scene, no particle placed, no target built (a body filled from a mesh has its mesh
// read, for its bounds). For the memory and disk checks that must come before the filling.
struct ScenePlan {
  struct Body {
    std::string name;
    double particles = 0;  // shape volume / spacing^dimension; for a mesh, its bounding box's
    bool mesh = false;     // particles is then an upper bound
    double spacing = 0;    // m, the spacing factor applied
    double thinnest = 0;   // m, the shape's smallest extent
  };
  std::string name;
  int dimension = 3;
  double end_time = 0;
  std::optional<double> fixed_dt;
  std::optional<double> mass_scaling_dt;  // effects.mass_scaling.target_dt
  OutputSettings output{};
  std::size_t targets = 0;
  std::vector<Body> bodies;
  double particles() const;
};

// While one lives, a mesh file that scenes name is read, cleaned and checked once: the
// plan, the estimate's samples and the scene itself reuse the surface read first for the
// same file with the same placement and options. A command makes one around its loads
// (every rank of a distributed run alike) and lets it go before the run, which keeps only
// the targets. One at a time, used from one thread.
class MeshReuse {
 public:
  MeshReuse();
  ~MeshReuse();
  MeshReuse(const MeshReuse&) = delete;
  MeshReuse& operator=(const MeshReuse&) = delete;
};

// Throws InputError as load_scene does for every problem of the keys.
ScenePlan plan_scene(const std::filesystem::path& file, const Overrides& overrides = {});

// Reads, validates and builds. Throws InputError naming file, line, column and key of
// every problem found.
Scene load_scene(const std::filesystem::path& file, const Overrides& overrides = {});

// The same for a scene already in memory (a test, a fuzzer, an editor): `file` names it in
// diagnostics, and mesh and table files are found relative to its folder.
Scene load_scene_text(std::string_view text, const std::filesystem::path& file,
                      const Overrides& overrides = {});

}  // namespace anvil::scene
