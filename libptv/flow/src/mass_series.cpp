#include "ptv/flow/mass_series.hpp"

#include <cmath>
#include <sstream>

#include "ptv/core/csv.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/output_dir.hpp"

namespace ptv::flow {

namespace {

struct RawRow {
  double t, m;
  bool valid;
  bool saturated;
  std::size_t line;
};

// Shared by the reader and make_series: drop NaN rows, check time order.
MassSeries finish(std::vector<RawRow>& rows, const std::string& source) {
  MassSeries s;
  s.source = source;
  const std::size_t total = rows.size();
  for (const auto& r : rows) {
    if (!r.valid) {
      ++s.dropped_nan;
      if (s.dropped_lines.size() < 20) s.dropped_lines.push_back(r.line);
      continue;
    }
    if (!s.time_s.empty() && !(r.t > s.time_s.back())) {
      const std::string where = r.line ? source + ":" + std::to_string(r.line)
                                       : source + " sample " + std::to_string(s.size());
      throw InputError(describe(where, "time must increase strictly: time_s = " + format_exact(r.t) +
                                           " after " + format_exact(s.time_s.back()) + " (sort the file or fix the clock)"));
    }
    s.time_s.push_back(r.t);
    s.mass_g.push_back(r.m);
    s.saturated.push_back(r.saturated ? 1 : 0);
    s.lines.push_back(r.line);
  }
  if (s.size() < 2)
    throw InputError(describe(source, "fewer than 2 valid rows (" + std::to_string(s.size()) + " valid, " +
                                          std::to_string(s.dropped_nan) + " with NaN/empty values)"));
  if (2 * s.dropped_nan > total)
    throw InputError(describe(source, std::to_string(s.dropped_nan) + " of " + std::to_string(total) +
                                          " rows have NaN/empty time or mass: refusing to fit"));
  return s;
}

}  // namespace

MassSeries read_mass_series(const std::filesystem::path& path, const SeriesReadOptions& o) {
  if (!std::isfinite(o.gain) || o.gain == 0.0)
    throw ConfigError(describe("loadcell.gain", "must be finite and non-zero, got " + format_exact(o.gain)));
  require_finite(o.offset, "loadcell.offset");
  // Streamed: only the two columns used are kept (DAQ exports have many).
  csv::Reader csv(path);
  const std::size_t ct = csv.require(o.time_column);
  const bool raw = !o.signal_column.empty();
  const std::size_t cm = csv.require(raw ? o.signal_column : o.mass_column);
  std::vector<RawRow> rows;
  while (csv.next()) {
    RawRow r{0, 0, true, false, csv.line()};
    double v = 0;
    for (std::size_t c : {ct, cm}) {
      const std::string_view cell = csv.cells()[c];
      const auto kind = csv::classify(cell, v);
      if (kind == csv::Cell::bad)
        throw InputError(describe(csv.at(), "column '" + csv.columns()[c] + "': not a finite number: '" +
                                                std::string(cell) + "'"));
      if (kind != csv::Cell::number) {
        r.valid = false;
        break;
      }
      if (c == ct) r.t = v;
      else r.m = v;
    }
    if (r.valid) {
      if (raw) {
        if (o.saturation_raw) r.saturated = (o.gain > 0) ? r.m >= *o.saturation_raw : r.m <= *o.saturation_raw;
        const double reading = r.m;
        r.m = o.gain * (reading - o.offset);
        if (!std::isfinite(r.m))
          throw InputError(describe(csv.at(), "column '" + o.signal_column + "': gain * (raw - offset) overflows for " +
                                                  format_sig(reading, 6)));
      }
      if (o.saturation_g && r.m >= *o.saturation_g) r.saturated = true;
    }
    rows.push_back(r);
  }
  return finish(rows, path.string());
}

MassSeries make_series(std::vector<double> t, std::vector<double> m, std::string source,
                       std::optional<double> saturation_g) {
  if (t.size() != m.size())
    throw InputError(describe(source, "time and mass arrays differ in length (" + std::to_string(t.size()) +
                                          " vs " + std::to_string(m.size()) + ")"));
  std::vector<RawRow> rows(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    const bool ok = std::isfinite(t[i]) && std::isfinite(m[i]);
    rows[i] = {t[i], m[i], ok, ok && saturation_g && m[i] >= *saturation_g, 0};
  }
  return finish(rows, source);
}

SeriesReadOptions series_options_from_config(const Config& c) {
  SeriesReadOptions o;
  o.time_column = c.get_string("loadcell.time_column", o.time_column);
  o.mass_column = c.get_string("loadcell.mass_column", o.mass_column);
  o.signal_column = c.get_string("loadcell.signal_column", o.signal_column);
  o.offset = c.get_double("loadcell.offset", o.offset);
  o.gain = c.get_double("loadcell.gain", o.gain);
  if (o.gain == 0.0) throw ConfigError(describe(c.where("loadcell.gain"), "must be non-zero, got 0"));
  if (auto v = c.get_double("loadcell.saturation_raw")) o.saturation_raw = *v;
  if (auto v = c.get_double("loadcell.saturation_g")) o.saturation_g = *v;
  return o;
}

void write_mass_series(const std::filesystem::path& path, const MassSeries& s) {
  std::string out = "time_s,mass_g\n";
  for (std::size_t i = 0; i < s.size(); ++i) out += format_exact(s.time_s[i]) + "," + format_exact(s.mass_g[i]) + "\n";
  write_text_atomic(path, out);
}

}  // namespace ptv::flow
