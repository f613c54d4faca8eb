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
    // --help and --version are "errors" with exit code 0: CLI11 prints them.
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    // Every other argument error reads like any other error: prefix, exit status 1.
    std::fprintf(stderr, "ptv: error: %s\nRun 'ptv%s%s --help' for the options.\n", e.what(),
                 app.get_subcommands().empty() ? "" : " ",
                 app.get_subcommands().empty() ? "" : app.get_subcommands().front()->get_name().c_str());
    return 1;
  } catch (const ptv::Error& e) {
    std::fprintf(stderr, "ptv: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ptv: internal error: %s\n", e.what());
    return 2;
  }
  return 0;
}
