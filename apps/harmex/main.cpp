// harmex: autonomous exploration with harmonic functions (Shade & Newman, ICRA 2011).
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "harmex/core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"harmex: complete 3D exploration with harmonic functions and stereo"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "harmex 0.1.0");
  int exit_code = 0;
  // Each subcommand registers itself here (one line each, one file each under apps/harmex).
  harmex::cli::add_field_command(app, exit_code);
  harmex::cli::add_explore_command(app, exit_code);
  harmex::cli::add_bench_command(app, exit_code);
  harmex::cli::add_stereo_command(app, exit_code);
  harmex::cli::add_world_command(app, exit_code);
  harmex::cli::add_vo_command(app, exit_code);
  harmex::cli::add_config_command(app, exit_code);
  harmex::cli::add_view_command(app, exit_code);
  harmex::cli::add_oracle_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "harmex: error: " << e.what() << " (see --help)\n";
    return 2;
  } catch (const harmex::Error& e) {
    std::cerr << "harmex: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    // Anything else is a bug, but the user still gets one line and a non-zero status.
    std::cerr << "harmex: internal error: " << e.what() << "\n";
    return 3;
  }
  return exit_code;
}
