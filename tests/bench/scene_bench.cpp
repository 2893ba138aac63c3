// Particle-steps per second of the paper's full physics (Mie-Gruneisen, J2, viscosity,
// kernel correction, boundary detection, penalty contact) on a mesh target
// (meshes/flat_anvil.stl), in 2-D and 3-D, and of the two schemes the speed targets are
// stated for (the Taylor bars' 3-D scheme; a 2-D bar at 50 neighbours), for a given particle
// count and thread count, and the share of the step each stage takes. tools/bench runs it and writes
// tests/bench/results.md; it asserts nothing about time.
//
//   scene_bench [--benchmark_filter=...] [--anvil_sizes=10000,100000] [--anvil_threads=1,2]
//   scene_bench --anvil_memory=DIM,N   # peak memory per particle: build, one step, print
//                                      # (one case per process: the peak is the process's)
//   scene_bench --anvil_memory=DIM,N,1 # the same with the Taylor bars' scheme
//   scene_bench --anvil_case=FILE      # a scene file run to its end: each stage's share
//   scene_bench --anvil_case=FILE --anvil_end_time=T  # ... run to T (s) instead
//   scene_bench --anvil_low_memory ... # any of the above as `anvil run --low-memory` runs it
#include "anvil/scene/scene.hpp"
#include "anvil/solver.hpp"

#include <benchmark/benchmark.h>
#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

// A steel block hitting the anvil's top face (y = 0) at 100 m/s, its bottom layer of particles
// 0.51 spacings above the face, just outside the contact radius of half a spacing: after the
// first two steps (0.008 spacings each) that layer is in contact and the block is stressed
// from below, so the fingerprint covers stresses and the contact pass does its full work.
// (With the layer a full spacing above, the block would meet the anvil only after about 65
// steps: the benchmark steps would never reach contact.) 2-D: 100 x 100 mm;
// 3-D: a 60 mm cube; the spacing gives `n`.
// The schemes the speed targets are stated for, each as a block hitting a rigid face at
// 100 m/s, its bottom layer 0.51 spacings above it (see above):
//  - paper: the paper's full physics on meshes/flat_anvil.stl (Mie-Gruneisen, J2, energy,
//    viscosity, kernel correction, boundary detection, contact), h = 1.5 spacing;
//  - taylor (3-D): the Taylor bars' scheme (cases/validation/taylor_copper_190.yaml): Johnson-Cook
//    copper with heating, the consistent corrected force, the viscosity's compression switch,
//    boundary detection, contact on a plane; h = 1.5 spacing, about 113 neighbours;
//  - bar (2-D): Wendland C2 at h = 2 spacings (about 50 neighbours), Mie-Gruneisen, J2,
//    viscosity, XSPH, energy, contact on a plane, no kernel correction.
enum class Scheme { paper, taylor, bar };

const char* scheme_name(Scheme s) {
  switch (s) {
    case Scheme::paper: return "FullPhysics";
    case Scheme::taylor: return "TaylorScheme";
    case Scheme::bar: return "Bar50";
  }
  return "?";
}

std::string scene_text(int dim, double n, Scheme scheme = Scheme::paper) {
  const double side = dim == 2 ? 100.0 : 60.0;
  const double dx = side / std::pow(n, 1.0 / dim);
  const double y0 = 0.01 * dx;  // the box's face; particle centres half a spacing inside
  const std::string shape =
      dim == 2 ? fmt::format("{{type: box, min: [{}, {}], max: [{}, {}]}}", -side / 2, y0, side / 2,
                             y0 + side)
               : fmt::format("{{type: box, min: [{}, {}, {}], max: [{}, {}, {}]}}", -side / 2, y0,
                             -side / 2, side / 2, y0 + side, side / 2);
  const std::string velocity = dim == 2 ? "[0, -100]" : "[0, -100, 0]";
  const std::string plane = dim == 2 ? "{type: plane, point: [0, 0], normal: [0, 1]}"
                                     : "{type: plane, point: [0, 0, 0], normal: [0, 1, 0]}";
  const std::string header =
      fmt::format("dimension: {}\nunits: mm\ntime: {{end: 1.0}}\noutput: {{interval: 1.0}}\n", dim);
  // The block: its material and, where given, its h / spacing (else the default, 1.5).
  const auto block = [&](const char* material, const char* h_over_spacing) {
    return fmt::format("bodies:\n  block: {{material: {}, shape: {}, spacing: {}, {}velocity: {}}}\n",
                       material, shape, dx, h_over_spacing, velocity);
  };
  const std::string steel = R"(materials:
  steel:
    density: 7850
    shear_modulus: 77.0e9
    eos: {type: mie_gruneisen, c0: 4580, s: 1.49, gamma0: 2.02}
    strength: {type: perfectly_plastic, yield_stress: 600.0e6}
)";
  if (scheme == Scheme::taylor)
    return header + R"(materials:
  copper:
    density: 8930
    shear_modulus: 47.7e9
    eos: {type: mie_gruneisen, c0: 3940, s: 1.489, gamma0: 2.02}
    strength: {type: johnson_cook, A: 90.0e6, B: 292.0e6, n: 0.31, C: 0.025, m: 1.09,
               reference_strain_rate: 1.0, melt_temperature: 1356, room_temperature: 298}
    specific_heat: 383
    initial_temperature: 298
)" + block("copper", "h_over_spacing: 1.5, ") +
           fmt::format("targets:\n  anvil: {{shape: {}}}\n", plane) + R"(effects:
  energy: true
  heating: true
  viscosity: {switch: compression}
  correction: {momentum: consistent}
  boundary: {threshold: 0.85}
  contact: true
)";
  if (scheme == Scheme::bar)
    return header + steel + block("steel", "h_over_spacing: 2.0, ") +
           fmt::format("targets:\n  anvil: {{shape: {}}}\n", plane) +
           "effects: {kernel: wendland_c2, energy: true, viscosity: true, xsph: true, contact: true}\n";
  return header + steel + block("steel", "") +
         fmt::format("targets:\n  anvil: {{shape: {{type: mesh, file: {}/meshes/flat_anvil.stl, units: mm}}}}\n",
                     ANVIL_SOURCE_DIR) +
         "effects: {energy: true, viscosity: true, correction: true, boundary: true, contact: true}\n";
}

bool low_memory = false;  // --anvil_low_memory

anvil::scene::Scene load(const std::filesystem::path& file, std::optional<double> end_time = {}) {
  anvil::scene::Overrides overrides;
  overrides.low_memory = low_memory;
  overrides.end_time = end_time;
  return anvil::scene::load_scene(file, overrides);
}

std::unique_ptr<anvil::Solver> make_solver(int dim, double n, Scheme scheme = Scheme::paper) {
  const auto path = std::filesystem::temp_directory_path() /
                    fmt::format("anvil_scene_bench_{}.yaml", ::getpid());
  std::ofstream(path) << scene_text(dim, n, scheme);
  anvil::scene::Scene scene = load(path);
  std::filesystem::remove(path);
  return anvil::Solver::create(std::move(scene.config));
}

double peak_rss_bytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return 1024.0 * static_cast<double>(usage.ru_maxrss);  // Linux: kilobytes
}

// Peak resident memory of building the solver and one step, per particle: everything the
// process holds (particles, neighbour lists, correction coefficients, the target's tree),
// less what it held before the scene was read.
int memory(int dim, double n, Scheme scheme) {
  const double before = peak_rss_bytes();
  const auto solver = make_solver(dim, n, scheme);
  solver->step();
  const double peak = peak_rss_bytes();
  const auto particles = static_cast<double>(solver->particle_count());
  // What the solver holds between steps, by part; the rest of the peak is what the passes
  // allocate within a step, the target's tree and the allocator's slack.
  std::string parts;
  double counted = 0;
  for (const auto& [part, bytes] : solver->memory_use()) {
    parts += fmt::format("\"{}\": {:.0f}, ", part, static_cast<double>(bytes) / particles);
    counted += static_cast<double>(bytes);
  }
  fmt::print("{{\"scheme\": \"{}\", \"low_memory\": {}, \"dimension\": {}, \"particles\": {}, "
             "\"bytes_per_particle\": {:.0f}, \"process_peak_bytes\": {:.0f}, "
             "\"held_between_steps\": {{{}\"rest of the peak\": {:.0f}}}}}\n",
             scheme_name(scheme), low_memory, dim, particles, (peak - before) / particles, peak,
             parts, (peak - before - counted) / particles);
  return 0;
}

// A whole scene (the paper's cases) run to its end time, or to `end_time`, with stage timing:
// the share of the step each stage takes, as one JSON line. Its steps include the neighbour
// builds a run pays for, which the benchmarks' few timed steps at 1e5 do not reach.
int whole_case(const std::string& file, std::optional<double> end_time) {
  const anvil::scene::Scene scene = load(file, end_time);
  const auto solver = anvil::Solver::create(scene.config);
  solver->time_stages(true);
  while (solver->time() < scene.config.time.end_time * (1 - 1e-12)) solver->step();
  double total = 0;
  const auto seconds = solver->stage_seconds();
  for (const auto& [name, t] : seconds) total += t;
  std::string shares;
  for (const auto& [name, t] : seconds)
    shares += fmt::format("{}\"{}\": {:.4f}", shares.empty() ? "" : ", ", name, t / total);
  std::string name = std::filesystem::path(file).stem().string();
  if (end_time) name += fmt::format(" to {:g} us", *end_time * 1e6);
  fmt::print("{{\"case\": \"{}\", \"particles\": {}, \"steps\": {}, \"cpu_seconds\": {:.3f}, "
             "\"builds\": {}, \"shares\": {{{}}}}}\n",
             name, solver->particle_count(), solver->steps(), total, solver->neighbour_builds(), shares);
  return 0;
}

void run(benchmark::State& state, int dim, double n, int threads, Scheme scheme) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  const auto solver = make_solver(dim, n, scheme);
  solver->step();  // first touch of every buffer
  solver->step();  // into contact
  solver->time_stages(true);
  for (auto _ : state) solver->step();
  omp_set_num_threads(before);

  const auto particles = static_cast<std::int64_t>(solver->particle_count());
  state.SetItemsProcessed(state.iterations() * particles);
  state.counters["particles"] = static_cast<double>(particles);
  state.counters["threads"] = threads;
  // A fingerprint of the state, to see that an optimisation changed no result bit: a hash
  // (FNV-1a) of every bit of the displacements and stresses, in the scene's particle order.
  // (A sum of positions hid the last bits behind their magnitude.)
  std::uint64_t fingerprint = 14695981039346656037ull;
  for (const auto& f : solver->fields())
    if (f.name == "displacement" || f.name == "stress")
      for (const double v : f.values) {
        std::uint64_t bits = 0;
        std::memcpy(&bits, &v, sizeof bits);
        for (int b = 0; b < 8; ++b) fingerprint = (fingerprint ^ ((bits >> (8 * b)) & 0xff)) * 1099511628211ull;
      }
  state.SetLabel(fmt::format("fingerprint {:016x}", fingerprint));
  double total = 0;
  const auto seconds = solver->stage_seconds();
  for (const auto& [name, s] : seconds) total += s;
  for (const auto& [name, s] : seconds) state.counters["stage:" + name] = total > 0 ? s / total : 0.0;
}

std::vector<long> list_flag(int& argc, char** argv, const std::string& flag, std::vector<long> fallback) {
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg.rfind(flag + "=", 0) != 0) continue;
    std::vector<long> out;
    std::stringstream in(arg.substr(flag.size() + 1));
    for (std::string item; std::getline(in, item, ',');) out.push_back(std::stol(item));
    for (int b = a; b + 1 < argc; ++b) argv[b] = argv[b + 1];
    --argc;
    return out;
  }
  return fallback;
}

}  // namespace

int main(int argc, char** argv) {
  for (int a = 1; a < argc; ++a)
    if (std::string(argv[a]) == "--anvil_low_memory") {
      low_memory = true;
      for (int b = a; b + 1 < argc; ++b) argv[b] = argv[b + 1];
      --argc;
      break;
    }
  std::optional<double> end_time;
  for (int a = 1; a < argc; ++a)
    if (std::string(argv[a]).rfind("--anvil_end_time=", 0) == 0) end_time = std::stod(argv[a] + 17);
  for (int a = 1; a < argc; ++a)
    if (std::string(argv[a]).rfind("--anvil_case=", 0) == 0) return whole_case(argv[a] + 13, end_time);
  const auto mem = list_flag(argc, argv, "--anvil_memory", {});
  if (mem.size() == 2 || mem.size() == 3)
    return memory(static_cast<int>(mem[0]), static_cast<double>(mem[1]),
                  mem.size() == 3 && mem[2] == 1 ? Scheme::taylor : Scheme::paper);
  const auto sizes = list_flag(argc, argv, "--anvil_sizes", {10000, 100000});
  const auto threads = list_flag(argc, argv, "--anvil_threads", {1, 2});
  const std::pair<Scheme, int> cases[] = {
      {Scheme::paper, 2}, {Scheme::paper, 3}, {Scheme::bar, 2}, {Scheme::taylor, 3}};
  for (const auto& [scheme, dim] : cases)
    for (const long n : sizes)
      for (const long t : threads) {
        // About 3e5 particle-steps per case (at least 3 steps), so a case takes seconds.
        const auto steps = std::max<long>(3, 300000 / n);
        benchmark::RegisterBenchmark(
            fmt::format("{}/{}D/n:{}/threads:{}", scheme_name(scheme), dim, n, t).c_str(),
            [dim, n, t, scheme](benchmark::State& s) { run(s, dim, double(n), int(t), scheme); })
            ->Iterations(steps)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime()
            ->MeasureProcessCPUTime();
      }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
