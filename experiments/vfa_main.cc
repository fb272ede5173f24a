// The vfa experiments CLI: git-style subcommands (docs/cli.md).

#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "ablate/ablate_command.h"
#include "autoland/autoland_command.h"
#include "compare_argmax/compare_argmax_command.h"
#include "compare_fitters/compare_fitters_command.h"
#include "demo/demo_command.h"
#include "pathplan/pathplan_command.h"
#include "projections/learn_projections_command.h"
#include "simulate/simulate_command.h"
#include "vfa/version.h"

int main(int argc, char** argv) {
  CLI::App app{"vfa " VFA_VERSION_STRING
               ": radial-basis value functions and inverse state projection "
               "(Buck, Beetz & Schmitt 2002)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", VFA_VERSION_STRING);
  vfa::experiments::RegisterDemoCommand(&app);
  vfa::experiments::RegisterCompareFittersCommand(&app);
  vfa::experiments::RegisterCompareArgmaxCommand(&app);
  vfa::experiments::RegisterSimulateCommand(&app);
  vfa::experiments::RegisterLearnProjectionsCommand(&app);
  vfa::experiments::RegisterAblateCommand(&app);
  vfa::experiments::RegisterPathplanCommand(&app);
  vfa::experiments::RegisterAutolandCommand(&app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "vfa: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vfa: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
