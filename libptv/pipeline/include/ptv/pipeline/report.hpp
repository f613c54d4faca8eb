#pragma once
// A report a person looks at: one self-contained HTML page for one run or a
// campaign of runs (`ptv report`, `ptv analyze --report`). Self-contained: the
// style is inline, every figure is inside the page (PNG as base64 data, SVG as
// markup), and the page has no script at all, so it opens from a mail or a
// USB stick with no server, no network and no JavaScript.
#include <filesystem>
#include <string>
#include <vector>

namespace ptv::pipeline {

struct ReportOptions {
  /// Run folders: the output of `ptv analyze` (stats/stats.json, run.json,
  /// tracks.h5) or of `ptv stats` (stats.json); a campaign is several.
  std::vector<std::filesystem::path> runs;
  /// What to call each run on the page (and its folder in the provenance);
  /// empty: the folder names. `ptv analyze --report` reports its staging
  /// folder under the output folder's name.
  std::vector<std::string> labels;
  /// Folders of campaign-wide results (`ptv series`, `ptv clogmap` outputs):
  /// their figures come first, under "Campaign figures".
  std::vector<std::filesystem::path> figure_dirs;
  std::string version;     ///< libptv version, for the provenance
  int overlay_frames = 4;  ///< frames in each run's overlay strip (0: none)
  int tail_frames = 10;    ///< track history drawn behind each particle in the strip, frames
};

/// The page. Per run: provenance (input, calibration, settings, the files
/// read), the statistics table (value, standard error, unit, n), every
/// figure found under the run folder (*.png, *.svg), an overlay strip
/// (detections and track tails over a few frames, drawn from tracks.h5 and the
/// footage run.json names; said in the warnings when they cannot be read) and
/// the warnings of the run. With several runs, first the runs table. Every
/// number cell carries its exact value in data-value. InputError naming the
/// folder when a run has no stats.json.
std::string report_html(const ReportOptions& o);

}  // namespace ptv::pipeline
