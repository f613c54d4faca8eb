// ptv: particle tracking velocimetry and DEM for 2D granular silo flows.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "cli.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/inputs.hpp"
#include "ptv/core/output_dir.hpp"

namespace {

// Every argument that names an existing file or folder is an input of the run,
// whatever flag gives it (ptv/core/inputs.hpp); an --overwrite output that holds
// one is refused here, before the command reads anything.
void protect_path_arguments(const CLI::App& sub) {
  namespace fs = std::filesystem;
  for (const CLI::Option* o : sub.get_options()) {
    if (o->check_lname("output")) continue;
    for (const auto& v : o->results()) {
      std::error_code ec;
      if (!v.empty() && fs::exists(fs::symlink_status(v, ec))) ptv::note_input(v);
    }
  }
  const CLI::Option* out = sub.get_option_no_throw("--output");
  const CLI::Option* overwrite = sub.get_option_no_throw("--overwrite");
  if (!out || !overwrite || out->results().empty() || overwrite->count() == 0) return;
  const fs::path target = ptv::output_folder_path(out->results().front());
  std::error_code ec;
  if (fs::is_directory(target, ec)) ptv::refuse_replacing_inputs(target);
}

}  // namespace

namespace {

// Levenshtein distance: how many single-character edits turn a into b.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// An unknown first word is a mistyped command: name the nearest one (at most
// two edits away, or the only command it begins), else list none.
int unknown_command(const std::string& word, const std::vector<ptv::cli::Command>& cmds) {
  std::string best;
  std::size_t best_distance = 3;
  for (const auto& c : cmds) {
    const std::size_t d = c.name.rfind(word, 0) == 0 ? 1 : edit_distance(word, c.name);
    if (d < best_distance) best = c.name, best_distance = d;
  }
  std::fprintf(stderr, "ptv: error: unknown command '%s'%s%s%s\nRun 'ptv --help' for the commands.\n", word.c_str(),
               best.empty() ? "" : "; did you mean '", best.c_str(), best.empty() ? "" : "'?");
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  ptv::clean_up_on_termination_signals();  // Ctrl-C, SIGTERM, SIGHUP: no staging folder left behind
  ptv::set_noting_inputs(true);            // one run a process: every file it reads is its input
  CLI::App app{"ptv: particle tracking velocimetry and DEM for 2D granular silo flows"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "ptv " PTV_VERSION);
  auto& cmds = ptv::cli::commands();
  std::sort(cmds.begin(), cmds.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  for (auto& c : cmds) c.setup(*app.add_subcommand(c.name, c.description));
  if (argc > 1 && argv[1][0] != '-' &&
      std::none_of(cmds.begin(), cmds.end(), [&](const auto& c) { return c.name == argv[1]; }))
    return unknown_command(argv[1], cmds);
  app.parse_complete_callback([&app] {
    for (const CLI::App* sub : app.get_subcommands()) protect_path_arguments(*sub);
  });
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
    std::fprintf(stderr, "ptv: error: %s\n", ptv::cli::as_flags(e.what()).c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ptv: internal error: %s\n", e.what());
    return 2;
  }
  return 0;
}
