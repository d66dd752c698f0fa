// recoat: the command line (ARCHITECTURE.md, "The command line"). One binary, a file per
// subcommand; each registers its options and its action with the CLI11 app here.
#include "tools/recoat/commands.hpp"

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"recoat: predicts how a binder-jet sand printer's recoater lays each layer"};
  app.require_subcommand(1);
  recoat::cli::add_run_command(app);
  recoat::cli::add_bench_command(app);
  recoat::cli::add_sweep_command(app);
  recoat::cli::add_effects_command(app);
  recoat::cli::add_calibrate_command(app);
  recoat::cli::add_predict_command(app);
  recoat::cli::add_pareto_command(app);
  recoat::cli::add_bridge_command(app);
  recoat::cli::add_replay_command(app);
  recoat::cli::add_demo_printer_command(app);
  recoat::cli::add_report_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints the reason; --help is success, anything else is bad input: status 2 for every
    // subcommand (docs/cli.md), not CLI11's own codes (105, 106, ...).
    return app.exit(e) == 0 ? 0 : 2;
  }
  return recoat::cli::exit_code();
}
