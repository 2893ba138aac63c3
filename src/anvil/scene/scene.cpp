#include "anvil/scene/scene.hpp"

#include "anvil/effects/effect_keys.hpp"
#include "anvil/output/checkpoint_file.hpp"
#include "anvil/rules.hpp"
#include "anvil/scene/parse.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace anvil::scene {
namespace {

using namespace detail;

// ---- Phase 1: parse and check everything, allocate nothing big --------------------------

struct ParsedScene {
  std::string name;
  SimulationConfig config;  // everything but bodies' particles and targets' surfaces
  OutputSettings output{};
  std::vector<BodySpec> bodies;
  std::vector<TargetSpec> targets;
};

class Parser {
 public:
  Parser(const std::filesystem::path& file, const YAML::Node& root)
      : file_(file), diag_(file), root_(root), resolved_(YAML::NodeType::Map) {}

  ParsedScene parse(const Overrides& overrides) {
    if (!root_.IsDefined() || root_.IsNull() || !root_.IsMap()) {
      diag_.error(root_.Mark(), "", "the scene must be a YAML mapping (see cases/README.md)");
      diag_.throw_if_any();
    }
    MapReader top(root_, "", diag_, resolved_);
    ParsedScene s;
    if (!(overrides.spacing_factor > 0) || !std::isfinite(overrides.spacing_factor))
      diag_.error("spacing_factor", fmt::format("must be > 0, got {}", overrides.spacing_factor));
    s.name = top.string("name", file_.stem().string());
    const std::size_t errors_before = diag_.count();
    s.config.dimension = top.integer("dimension", 3, 2, 3);
    s.config.store_pairs = !overrides.low_memory;
    // Every vector's length follows the dimension: with a bad one, they would all be reported.
    if (diag_.count() > errors_before) diag_.throw_if_any();
    dim_ = s.config.dimension;
    const std::string units = top.choice("units", {"m", "mm"}, "m");
    length_ = units == "mm" ? 1e-3 : 1.0;

    MapReader time = top.map("time");
    s.config.time.end_time = time.number("end", Range::positive(), "s");
    if (overrides.end_time) {
      s.config.time.end_time = *overrides.end_time;
      resolved_["time"]["end"] = *overrides.end_time;
    }
    s.config.time.cfl = time.number("cfl", 0.3, {0.0, 1.0, true, false});
    s.config.time.fixed_dt = time.optional_number("fixed_dt", Range::positive(), "s");
    const double faster = time.number("tool_speed_scale", 1.0, {1.0, std::numeric_limits<double>::infinity()});
    s.config.time.tool_speed_scale = faster;
    time.finish();

    MapReader output = top.map("output");
    s.output.interval = output.number("interval", Range::positive(), "s");
    s.output.checkpoint = parse_checkpoint(output, overrides);
    output.finish();
    // The scene's times are the process's; the run plays the process `faster` times faster.
    s.config.time.end_time /= faster;
    s.output.interval /= faster;
    if (s.output.checkpoint.interval) *s.output.checkpoint.interval /= faster;

    std::vector<std::string> material_names;
    for (auto& [name, m] : top.named_entries("materials")) {
      material_names.push_back(name);
      material_marks_.push_back(m.mark());
      s.config.materials.push_back(parse_material(context(), name, m));
    }
    if (s.config.materials.empty())
      diag_.error(top.mark(), "materials", "is required: give at least one material");

    double smallest_spacing = 0;  // a target's mesh is resolved for the finest body
    for (auto& [name, b] : top.named_entries("bodies")) {
      s.bodies.push_back(parse_body(context(), name, b, material_names, overrides));
      if (const double spacing = s.bodies.back().spacing; spacing > 0)
        smallest_spacing = smallest_spacing == 0 ? spacing : std::min(smallest_spacing, spacing);
    }
    if (s.bodies.empty()) diag_.error(top.mark(), "bodies", "is required: give at least one body");

    for (auto& [name, t] : top.named_entries("targets"))
      s.targets.push_back(parse_target(context(), name, t, smallest_spacing));

    MapReader effects = top.map("effects");
    parse_effects(effects, s);
    effects.finish();
    top.finish();
    check_combinations(s, effects);
    diag_.throw_if_any();
    return s;
  }

  Diagnostics& diagnostics() { return diag_; }
  const YAML::Node& resolved() const { return resolved_; }

 private:
  SceneContext context() { return {file_, diag_, resolved_, dim_, length_}; }

  CheckpointSettings parse_checkpoint(MapReader& output, const Overrides& overrides) {
    MapReader m = output.map("checkpoint");
    CheckpointSettings c;
    c.interval = m.optional_number("interval", Range::positive(), "s");
    c.wall_interval = m.optional_number("wall_interval", Range::positive(), "s");
    if (m.present() && !m.has("interval") && !m.has("wall_interval"))
      diag_.error(m.mark(), m.path(),
                  "give interval (simulated s between checkpoints), wall_interval (wall-clock s), "
                  "or both; leave out checkpoint for none");
    m.finish();
    const auto set = [&](const char* key, std::optional<double>& value, std::optional<double> given) {
      if (!given) return;
      if (!(*given > 0) || !std::isfinite(*given))
        diag_.error(fmt::format("output.checkpoint.{}", key),
                    fmt::format("(from the command line) must be > 0 s, got {}", *given));
      value = given;
      resolved_["output"]["checkpoint"][key] = *given;
    };
    set("interval", c.interval, overrides.checkpoint_interval);
    set("wall_interval", c.wall_interval, overrides.checkpoint_wall_interval);
    return c;
  }

  void parse_effects(MapReader& effects, ParsedScene& s) {
    Effects& e = s.config.effects;
    e.kernel = effects.choice("kernel", {"cubic_spline", "wendland_c2"}, "cubic_spline") == "wendland_c2"
                   ? KernelType::wendland_c2
                   : KernelType::cubic_spline;
    read_effects(effects, dim_, e);
  }

  // The rule set of the configuration (rules.hpp), each problem at its key's line: a
  // material's own key at the material, the others at the effects section.
  void check_combinations(ParsedScene& s, MapReader& effects) {
    for (const ConfigProblem& p : anvil::check_combinations(s.config, s.targets.size())) {
      const bool at_material = p.material >= 0 && static_cast<std::size_t>(p.material) < material_marks_.size();
      diag_.error(at_material ? material_marks_[static_cast<std::size_t>(p.material)] : effects.mark(), p.key,
                  p.message);
    }
  }

  std::filesystem::path file_;
  Diagnostics diag_;
  YAML::Node root_;
  YAML::Node resolved_;
  int dim_ = 3;
  double length_ = 1.0;
  std::vector<YAML::Mark> material_marks_;
};

// ---- Phase 2: build particles and targets -----------------------------------------------

Scene build_scene(const std::filesystem::path& file, const YAML::Node& root, const Overrides& overrides) {
  Parser parser(file, root);
  ParsedScene parsed = parser.parse(overrides);

  Scene scene;
  scene.file = file;
  scene.name = parsed.name;
  scene.output = parsed.output;
  scene.config = std::move(parsed.config);
  for (const BodySpec& b : parsed.bodies) {
    try {
      scene.config.bodies.push_back(build_body(scene.config.dimension, b, overrides.max_particles, scene.reports));
    } catch (const std::exception& e) {  // a mesh that bounds no volume, a fill with no particle
      parser.diagnostics().error(b.mark, "bodies." + b.name, e.what());
    }
  }
  std::optional<PenaltyContact>& contact = scene.config.effects.contact;
  const bool allowed = contact && contact->allow_initial_penetration;
  bool any_overlap = false;
  for (const TargetSpec& t : parsed.targets) {
    try {
      scene.config.targets.push_back(
          build_target(scene.config.dimension, t, scene.config.time.tool_speed_scale, scene.reports));
      for (const BodyParticles& b : scene.config.bodies) {
        const Material& material = scene.config.materials[static_cast<std::size_t>(b.material)];
        const Target& target = scene.config.targets.back();
        const StartAgainstTarget start = examine_start(scene.config.dimension, target, b, material,
                                                       contact ? contact->depth_factor : 1.0);
        if (start.behind) parser.diagnostics().error(t.mark, "targets." + t.name, starts_behind(target, b, start));
        if (start.overlapping && contact) {
          any_overlap = true;
          scene.reports.push_back(overlap_report(scene.config.dimension, target, b, start, allowed, kinetic_energy(b, material)));
        }
      }
    } catch (const std::exception& e) {  // GeometryError: an unusable mesh or table
      parser.diagnostics().error(t.mark, "targets." + t.name, e.what());
    }
  }
  // Nothing starts within reach of a target: the allowance would stay zero, so the solver
  // keeps none (no array, no field), and the step is the penalised one bit for bit.
  if (allowed && !any_overlap) contact->allow_initial_penetration = false;
  if (const double f = scene.config.time.tool_speed_scale; f != 1.0) {
    scene.reports.push_back(fmt::format("tool speed scale {:g}: the targets move {:g} times faster; the run ends at "
                                        "{:.4g} s (time.end / {:g}) with a frame every {:.4g} s",
                                        f, f, scene.config.time.end_time, f, scene.output.interval));
    for (const Material& m : scene.config.materials) {
      const auto* jc = std::get_if<JohnsonCookStrength>(&m.strength);
      const auto* za = std::get_if<ZerilliArmstrongStrength>(&m.strength);
      if ((jc && jc->C != 0.0) || (za && za->C4 != 0.0))
        scene.reports.push_back(fmt::format("note: material '{}' is rate-sensitive: it flows at {:g} times the "
                                            "process's strain rates, which raises its flow stress",
                                            m.name, f));
    }
  }
  parser.diagnostics().throw_if_any();
  YAML::Emitter out;
  out << parser.resolved();
  scene.resolved_yaml = std::string(out.c_str()) + "\n";
  YAML::Node identity = YAML::Clone(parser.resolved());
  if (identity["output"]) identity["output"].remove("checkpoint");
  YAML::Emitter identity_text;
  identity_text << identity;
  scene.hash = output::fnv1a(identity_text.c_str());
  return scene;
}

}  // namespace

double ScenePlan::particles() const {
  double n = 0;
  for (const Body& b : bodies) n += b.particles;
  return n;
}

ScenePlan plan_scene(const std::filesystem::path& file, const Overrides& overrides) {
  Parser parser(file, load_yaml_file(file));
  const ParsedScene parsed = parser.parse(overrides);
  ScenePlan plan;
  plan.name = parsed.name;
  plan.dimension = parsed.config.dimension;
  plan.end_time = parsed.config.time.end_time;
  plan.fixed_dt = parsed.config.time.fixed_dt;
  if (parsed.config.effects.mass_scaling) plan.mass_scaling_dt = parsed.config.effects.mass_scaling->target_dt;
  plan.output = parsed.output;
  plan.targets = parsed.targets.size();
  const int dim = plan.dimension;
  for (const BodySpec& b : parsed.bodies) {
    try {
      plan.bodies.push_back(plan_body(dim, b));
    } catch (const std::exception& e) {  // a mesh that cannot be read, as build_body reports it
      parser.diagnostics().error(b.mark, "bodies." + b.name, e.what());
    }
  }
  parser.diagnostics().throw_if_any();
  return plan;
}

Scene load_scene(const std::filesystem::path& file, const Overrides& overrides) {
  return build_scene(file, load_yaml_file(file), overrides);
}

Scene load_scene_text(std::string_view text, const std::filesystem::path& file, const Overrides& overrides) {
  return build_scene(file, load_yaml_text(text, file), overrides);
}

}  // namespace anvil::scene
