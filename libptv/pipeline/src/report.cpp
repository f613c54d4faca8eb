// The HTML report (report.hpp): gathering what each run folder holds, and the page.
#include "ptv/pipeline/report.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <optional>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "ptv/analysis/observables.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/format.hpp"
#include "report_html.hpp"

namespace ptv::pipeline {

namespace fs = std::filesystem;
using detail::escape;

namespace {

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw InputError(describe(p.string(), "cannot open"));
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(describe(p.string(), std::string("not valid JSON: ") + e.what()));
  }
}

// What the page shows of one run folder.
struct RunData {
  std::string name, shown_dir;
  fs::path dir, stats_path;
  nlohmann::json stats, run;  // run: run.json, or null
  std::vector<fs::path> figures;
  std::vector<std::string> warnings;
};

// The figures (*.png, *.svg) under `dir`, sorted; frame_first.png (a raw
// frame, already under the quiver plot) left out, and so are hidden folders:
// the staging folders (.NAME.partial-*) of runs still being written beside it.
std::vector<fs::path> figures_under(const fs::path& dir) {
  std::vector<fs::path> out;
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator(); ++it) {
    const fs::path& p = it->path();
    if (p.filename().string().rfind('.', 0) == 0) {
      if (it->is_directory()) it.disable_recursion_pending();
      continue;
    }
    const auto ext = p.extension();
    if (it->is_regular_file() && (ext == ".png" || ext == ".svg") && p.filename() != "frame_first.png")
      out.push_back(p);
  }
  std::sort(out.begin(), out.end());
  return out;
}

RunData gather(const fs::path& dir, const std::string& label) {
  RunData r;
  r.dir = dir;
  r.name = fs::absolute(dir).lexically_normal().filename().string();
  if (r.name.empty()) r.name = fs::absolute(dir).lexically_normal().parent_path().filename().string();
  const auto abs = fs::absolute(dir).lexically_normal();
  if (r.name == "stats" && abs.has_parent_path()) r.name = abs.parent_path().filename().string();  // run/stats
  r.shown_dir = dir.string();
  if (!label.empty()) r.name = r.shown_dir = label;
  for (const auto& candidate : {dir / "stats.json", dir / "stats" / "stats.json"})
    if (fs::is_regular_file(candidate)) r.stats_path = candidate;
  if (r.stats_path.empty())
    throw InputError(describe(dir.string(), "no stats.json (expected the output folder of ptv analyze or ptv stats)"));
  r.stats = read_json(r.stats_path);
  if (fs::is_regular_file(dir / "run.json")) r.run = read_json(dir / "run.json");
  r.figures = figures_under(dir);
  for (const auto* j : {&r.stats, &r.run})
    for (const char* key : {"warnings"})
      if (j->is_object() && j->contains(key) && (*j)[key].is_array())
        for (const auto& w : (*j)[key]) r.warnings.push_back(w.is_string() ? w.get<std::string>() : w.dump());
  if (r.run.is_object() && r.run.contains("tracking_summary") && r.run["tracking_summary"].contains("warnings"))
    for (const auto& w : r.run["tracking_summary"]["warnings"]) r.warnings.push_back("tracking: " + w.get<std::string>());
  return r;
}

// A JSON value as short text for the provenance table.
std::string text_of(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return format_sig(v.get<double>(), 6);
  return v.dump();
}

std::string provenance(const RunData& r, const std::string& version) {
  std::vector<std::pair<std::string, std::string>> rows{{"run folder", r.shown_dir},
                                                        {"statistics", fs::relative(r.stats_path, r.dir).string()},
                                                        {"libptv", version}};
  const auto add = [&](const nlohmann::json& j, const std::string& path, const std::string& label) {
    const nlohmann::json* v = &j;
    std::istringstream parts(path);
    for (std::string key; std::getline(parts, key, '.');) {
      if (!v->is_object() || !v->contains(key)) return;
      v = &(*v)[key];
    }
    rows.emplace_back(label, text_of(*v));
  };
  for (const auto& [path, label] : std::vector<std::pair<std::string, std::string>>{
           {"input.path", "input"}, {"input.description", "input (as read)"}, {"config_file", "config"},
           {"calibration", "calibration"}, {"run", "run"}, {"tracking_summary.detect_mode", "detection mode"},
           {"tracking_summary.frames", "frames tracked"}, {"tracking_summary.tracks", "tracks"}})
    add(r.run, path, label);
  for (const auto& [path, label] : std::vector<std::pair<std::string, std::string>>{
           {"source", "tracks read"}, {"calibration_source", "calibration from"}, {"window", "time window"},
           {"method", "method"}, {"assumptions", "assumptions"}, {"config", "statistics settings"}})
    add(r.stats, path, label);
  // A run reported under a label (ptv analyze --report: its staging folder)
  // names its files by the label's folder, where they will be.
  const auto shown = [&](std::string v) {
    if (r.shown_dir == r.dir.string()) return v;
    for (const std::string& from : {r.dir.string(), r.dir.lexically_normal().string(), fs::absolute(r.dir).string()})
      for (std::size_t at = 0; !from.empty() && (at = v.find(from, at)) != std::string::npos; at += r.shown_dir.size())
        v.replace(at, from.size(), r.shown_dir);
    return v;
  };
  std::string html = "<table class=\"provenance\">\n";
  for (const auto& [k, v] : rows) html += "<tr><th>" + escape(k) + "</th><td>" + escape(shown(v)) + "</td></tr>\n";
  return html + "</table>\n";
}

std::optional<double> number_at(const nlohmann::json& j, std::string_view key) {
  const std::string k(key);
  if (!j.contains(k) || !j[k].is_number()) return std::nullopt;
  return j[k].get<double>();
}

std::string stats_table(const RunData& r) {
  std::string html = "<table class=\"stats\" data-run=\"" + escape(r.name) +
                     "\">\n<tr><th>observable</th><th>value</th><th>standard error</th><th>unit</th></tr>\n";
  for (const auto& o : analysis::kObservables) {
    html += "<tr><th>" + escape(std::string(o.label)) + "</th>" +
            detail::number_cell(std::string(o.key), number_at(r.stats, o.key), 6);
    html += o.stderr_key.empty() ? "<td>-</td>"
                                 : detail::number_cell(std::string(o.stderr_key), number_at(r.stats, o.stderr_key), 2);
    html += "<td>" + escape(std::string(o.unit)) + "</td></tr>\n";
  }
  for (const char* key : {"n_samples", "n_frames", "n_frames_with_samples"})
    html += std::string("<tr><th>") + key + "</th>" + detail::number_cell(key, number_at(r.stats, key), 12) +
            "<td>-</td><td>1</td></tr>\n";
  return html + "</table>\n";
}

std::string figures(const std::vector<fs::path>& files, const fs::path& dir) {
  std::string html;
  for (const auto& f : files) {
    const std::string caption = fs::relative(f, dir).string();
    html += "<figure>" + detail::inline_image(f) + "<figcaption>" + escape(caption) + "</figcaption></figure>\n";
  }
  return html.empty() ? "<p>No figures in this folder.</p>\n" : html;
}

std::string warnings(const std::vector<std::string>& w) {
  if (w.empty()) return "<p class=\"none\">No warnings.</p>\n";
  std::string html = "<ul class=\"warnings\">\n";
  for (const auto& s : w) html += "<li>" + escape(s) + "</li>\n";
  return html + "</ul>\n";
}

std::string runs_table(const std::vector<RunData>& runs) {
  std::string html = "<table class=\"runs\">\n<tr><th>run</th>";
  for (const auto& o : analysis::kObservables) html += "<th>" + escape(std::string(o.label)) + "</th>";
  html += "<th>n_samples</th></tr>\n";
  for (const auto& r : runs) {
    html += "<tr data-run=\"" + escape(r.name) + "\"><th><a href=\"#run-" + escape(r.name) + "\">" + escape(r.name) +
            "</a></th>";
    for (const auto& o : analysis::kObservables) html += detail::number_cell(std::string(o.key), number_at(r.stats, o.key), 4);
    html += detail::number_cell("n_samples", number_at(r.stats, "n_samples"), 12) + "</tr>\n";
  }
  return html + "</table>\n";
}

}  // namespace

std::string report_html(const ReportOptions& o) {
  if (o.runs.empty()) throw ConfigError("report: no run folders given");
  if (!o.labels.empty() && o.labels.size() != o.runs.size()) throw std::logic_error("report: one label per run");
  std::vector<RunData> runs;
  for (std::size_t k = 0; k < o.runs.size(); ++k) runs.push_back(gather(o.runs[k], o.labels.empty() ? "" : o.labels[k]));
  std::map<std::string, int> seen;  // names are anchors: make them unique
  for (auto& r : runs)
    if (int n = ++seen[r.name]; n > 1) r.name += "-" + std::to_string(n);
  std::string title = "libptv report: " + runs.front().name;
  if (runs.size() > 1) title += " and " + std::to_string(runs.size() - 1) + " more";
  std::string body = "<h1>" + escape(title) + "</h1>\n";
  if (runs.size() > 1) body += "<h2>Runs</h2>\n" + runs_table(runs);
  if (!o.figure_dirs.empty()) body += "<h2>Campaign figures</h2>\n";
  for (const auto& dir : o.figure_dirs) {
    if (!fs::is_directory(dir)) throw InputError(describe(dir.string(), "no such folder (campaign figures)"));
    body += "<h3>" + escape(dir.filename().empty() ? dir.string() : dir.filename().string()) + "</h3>\n" +
            figures(figures_under(dir), dir);
  }
  for (auto& r : runs) {
    const std::string strip = detail::overlay_strip(r.dir, r.run, o.overlay_frames, o.tail_frames, r.warnings);
    body += "<section id=\"run-" + escape(r.name) + "\">\n<h2>" + escape(r.name) + "</h2>\n";
    body += "<h3>Provenance</h3>\n" + provenance(r, o.version);
    body += "<h3>Statistics (region A)</h3>\n" + stats_table(r);
    body += "<h3>Figures</h3>\n" + figures(r.figures, r.dir);
    body += "<h3>Detections and tracks</h3>\n" + strip;
    body += "<h3>Warnings</h3>\n" + warnings(r.warnings) + "</section>\n";
  }
  return detail::page(title, body);
}

}  // namespace ptv::pipeline
