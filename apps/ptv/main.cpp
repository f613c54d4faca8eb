// ptv: particle tracking velocimetry and DEM for 2D granular silo flows.
#include <algorithm>
#include <cstdio>
#include <exception>

#include "cli.hpp"
#include "ptv/core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"ptv: particle tracking velocimetry and DEM for 2D granular silo flows"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "ptv 0.1.0");
  auto& cmds = ptv::cli::commands();
  std::sort(cmds.begin(), cmds.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  for (auto& c : cmds) c.setup(*app.add_subcommand(c.name, c.description));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const ptv::Error& e) {
    std::fprintf(stderr, "ptv: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ptv: internal error: %s\n", e.what());
    return 2;
  }
  return 0;
}
