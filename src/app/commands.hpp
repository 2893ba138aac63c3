#pragma once
// Each subcommand of `anvil` lives in its own file and registers itself here.
#include "anvil/run/estimate.hpp"

#include <CLI/CLI.hpp>

#include <optional>

namespace anvil::app {

// Exit codes shared by every command.
inline constexpr int exit_ok = 0;
inline constexpr int exit_bad_input = 2;
inline constexpr int exit_numerical_failure = 3;

// A command adds its subcommand to `app` and, when it runs, stores its exit code in
// `exit_code` (through the callback CLI11 calls after parsing).
using CommandRegistrar = void (*)(CLI::App& app, int& exit_code);

void add_run_command(CLI::App& app, int& exit_code);
void add_check_command(CLI::App& app, int& exit_code);
void add_estimate_command(CLI::App& app, int& exit_code);
void add_mesh_command(CLI::App& app, int& exit_code);

// --memory-limit SIZE (8G, 512M: powers of 1000; 8GiB: of 1024) on the commands that predict a
// scene's memory before they load it.
void add_memory_limit_option(CLI::App& cmd, std::optional<double>& limit);

// --low-memory on the same commands: the neighbour pairs' kernel values evaluated in each
// pass instead of stored (scene::Overrides::low_memory).
void add_low_memory_option(CLI::App& cmd, bool& low_memory);

// --memory-limit when given, else what this process may use (run::available_memory).
run::MemoryBudget memory_budget(const std::optional<double>& limit);

// Prints the one line of run::memory_refusal to stderr and returns false when the estimate
// does not fit the budget.
bool fits_memory(const run::Estimate& estimate, const run::MemoryBudget& budget, double spacing_factor);

}  // namespace anvil::app
