// Registration of the subcommands and what they share (exit status, peak memory, JSON output).
#pragma once

#include <CLI/CLI.hpp>
#include <cstddef>
#include <string>

namespace recoat::cli {

void add_run_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_effects_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);
void add_predict_command(CLI::App& app);
void add_pareto_command(CLI::App& app);
void add_bridge_command(CLI::App& app);
void add_replay_command(CLI::App& app);
void add_demo_printer_command(CLI::App& app);
void add_report_command(CLI::App& app);

// A subcommand's action sets the process exit code here (0 success, 1 runtime failure,
// 2 bad input); main() returns it.
void set_exit_code(int code);
int exit_code();

// Prints "recoat <command>: <reason>" on stderr as one line.
void report_error(const std::string& command, const std::string& reason);

// Peak resident set size of this process (VmHWM), bytes; 0 if unknown.
std::size_t peak_rss_bytes();

}  // namespace recoat::cli
