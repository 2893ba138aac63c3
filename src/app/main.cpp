// The `anvil` command line. Each subcommand is registered by its own file (see commands.hpp);
// this file only lists them.
#include "anvil/build_info.hpp"
#include "anvil/isa.hpp"
#include "anvil/parallel/comm.hpp"
#include "commands.hpp"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace anvil::app {
// One line per subcommand, in the order `anvil --help` lists them.
constexpr std::array registrars{
    &add_run_command,
    &add_check_command,
    &add_estimate_command,
    &add_mesh_command,
};
}  // namespace anvil::app

int main(int argc, char** argv) {
  // Idle OpenMP threads sleep rather than spin unless the user says otherwise: on a shared or
  // oversubscribed machine spinning threads took 4.7x the CPU time of the step (2 threads, 1e4
  // particles, tests/bench/results.md). The OpenMP runtime reads the variable once, when it is
  // loaded, so the program starts itself again with it set (if that fails, it runs as it is).
  if (std::getenv("OMP_WAIT_POLICY") == nullptr) {
    ::setenv("OMP_WAIT_POLICY", "passive", 1);
    ::execv("/proc/self/exe", argv);
  }
  // The instruction set of the pair loops, chosen (or read from ANVIL_ISA) before any command.
  try {
    anvil::active_isa();
  } catch (const std::runtime_error& e) {
    fmt::print(stderr, "anvil: {}\n", e.what());
    return anvil::app::exit_bad_input;
  }
  // A run started by mpirun or srun is one rank of a distributed run (parallel/comm.hpp).
  anvil::parallel::Session mpi(argc, argv);
  CLI::App app{"Anvil: SPH impact and forming against rigid tools of any shape", "anvil"};
  app.set_version_flag("--version", [] { return anvil::build_info(); },
                       "Print the version of Anvil and of the libraries it was built with");
  app.require_subcommand(0, 1);
  int exit_code = anvil::app::exit_ok;
  for (auto add : anvil::app::registrars) add(app, exit_code);
  // Under mpirun every rank has the same words and does the same work: `anvil run` shares it
  // out and speaks through rank 0; the other commands (check, estimate, mesh), the help and
  // the errors are said by rank 0 alone, the other ranks' output going nowhere.
  const bool speaks = anvil::parallel::world().root();
  if (!speaks)
    for (CLI::App* sub : app.get_subcommands([](CLI::App* s) { return s->get_name() != "run"; }))
      sub->preparse_callback([](std::size_t) {
        // Should /dev/null not open, the stream is closed: as silent.
        [[maybe_unused]] std::FILE* out = std::freopen("/dev/null", "w", stdout);
        [[maybe_unused]] std::FILE* err = std::freopen("/dev/null", "w", stderr);
      });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = speaks ? app.exit(e) : e.get_exit_code();
    return code == 0 ? anvil::app::exit_ok : anvil::app::exit_bad_input;
  }
  if (app.get_subcommands().empty() && speaks) fmt::print("{}", app.help());
  return exit_code;
}
