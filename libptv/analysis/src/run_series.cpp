#include "ptv/analysis/run_series.hpp"

#include <algorithm>
#include <sstream>

#include "ptv/analysis/accumulate.hpp"
#include "ptv/analysis/observables.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/format.hpp"

namespace ptv::analysis {
namespace fs = std::filesystem;

namespace {

std::int64_t count_or_zero(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || j[key].is_null()) return 0;
  if (!j[key].is_number()) throw InputError(describe(where, std::string("field '") + key + "' must be a number or null"));
  return j[key].get<std::int64_t>();
}

std::string cell(const std::optional<double>& v) { return v ? format_exact(*v) : ""; }

}  // namespace

SeriesRun series_run_from_json(const nlohmann::json& j, const std::string& name, const std::string& where) {
  if (!j.is_object()) throw InputError(describe(where, "stats.json is not a JSON object"));
  if (!j.contains("run")) throw InputError(describe(where, "no 'run' metadata (shape, W, L)"));
  SeriesRun r;
  r.name = name;
  r.run = run_info_from_json(j["run"], where + ": run");
  r.observables = observables_from_json(j, where);
  r.n_samples = count_or_zero(j, "n_samples", where);
  r.n_frames = count_or_zero(j, "n_frames", where);
  return r;
}

std::string series_csv(std::vector<SeriesRun> runs) {
  std::sort(runs.begin(), runs.end(), [](const SeriesRun& a, const SeriesRun& b) {
    const auto ka = std::make_tuple(a.run.obstacle_shape, a.run.exit_width_mm.value_or(-1),
                                    a.run.obstacle_height_mm.value_or(1e300), a.name);
    const auto kb = std::make_tuple(b.run.obstacle_shape, b.run.exit_width_mm.value_or(-1),
                                    b.run.obstacle_height_mm.value_or(1e300), b.name);
    return ka < kb;
  });
  std::ostringstream s;
  s << "name,shape,W_mm,L_mm";
  for (const auto& o : kObservables) {
    s << "," << o.key;
    if (o.stderr_) s << "," << o.stderr_key;
  }
  s << ",n_samples,n_frames\n";
  for (const auto& r : runs) {
    s << r.name << "," << r.run.obstacle_shape << "," << cell(r.run.exit_width_mm) << ","
      << cell(r.run.obstacle_height_mm);
    for (const auto& o : kObservables) {
      s << "," << cell(r.observables.*o.value);
      if (o.stderr_) s << "," << cell(r.observables.*o.stderr_);
    }
    s << "," << r.n_samples << "," << r.n_frames << "\n";
  }
  return s.str();
}

std::optional<double> no_obstacle_level(const std::vector<SeriesRun>& runs, bool tgx) {
  Welford w;
  for (const auto& r : runs) {
    if (!r.no_obstacle()) continue;
    const auto& v = tgx ? r.observables.tgx_mm2_s2 : r.observables.phi;
    if (v) w.add(*v);
  }
  return w.mean();
}

}  // namespace ptv::analysis
