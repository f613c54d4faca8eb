#include "ptv/compare/compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "ptv/analysis/observables.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/json.hpp"
#include "ptv/core/output_dir.hpp"
#include "pdf.hpp"

namespace fs = std::filesystem;

namespace ptv::compare {

namespace detail {

std::optional<Pdf> pdf_of(const nlohmann::json& stats, const std::string& key) {
  if (!stats.contains(key)) return std::nullopt;
  const auto& p = stats[key];
  if (!p.contains("edges_mm_s") || !p.contains("density")) return std::nullopt;
  Pdf pdf;
  for (const auto& e : p["edges_mm_s"]) pdf.edges.push_back(e.get<double>());
  for (const auto& d : p["density"]) pdf.density.push_back(d.is_number() ? d.get<double>() : 0.0);
  if (pdf.edges.size() != pdf.density.size() + 1 || pdf.density.empty()) return std::nullopt;
  if (p.contains("density_stderr") && p["density_stderr"].size() == pdf.density.size())
    for (const auto& e : p["density_stderr"])
      pdf.density_stderr.push_back(e.is_number() ? e.get<double>() : std::numeric_limits<double>::quiet_NaN());
  double total = 0;
  for (std::size_t i = 0; i < pdf.density.size(); ++i) total += pdf.density[i] * (pdf.edges[i + 1] - pdf.edges[i]);
  if (!(total > 0)) return std::nullopt;
  return pdf;
}

}  // namespace detail

using detail::Pdf;
using detail::pdf_of;

namespace {

// CDF of a histogram density at v (linear inside bins).
double cdf(const Pdf& p, double v) {
  double acc = 0;
  for (std::size_t i = 0; i < p.density.size(); ++i) {
    const double a = p.edges[i], b = p.edges[i + 1];
    if (v >= b) acc += p.density[i] * (b - a);
    else {
      if (v > a) acc += p.density[i] * (v - a);
      break;
    }
  }
  return acc;
}

std::optional<double> kolmogorov(const Pdf& a, const Pdf& b) {
  std::vector<double> xs = a.edges;
  xs.insert(xs.end(), b.edges.begin(), b.edges.end());
  double d = 0;
  // Both CDFs are piecewise linear between the union of edges: the max is at an edge.
  for (double x : xs) d = std::max(d, std::abs(cdf(a, x) - cdf(b, x)));
  return d;
}

// A table cell: the value to `digits` significant digits, "-" when undefined.
std::string cell(const std::optional<double>& v, int digits) { return v ? format_sig(*v, digits) : "-"; }

}  // namespace

Run load_run(const fs::path& path, const std::string& label) {
  std::error_code ec;
  fs::path file = fs::is_directory(path, ec) ? path / "stats.json" : path;
  if (const auto why = unreadable_reason(file); !why.empty())
    throw InputError(describe(file.string(), why + " (expected a stats.json from ptv stats)"));
  auto j = nlohmann::json::parse(read_text(file), nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw InputError(describe(file.string(), "not a JSON object"));
  for (const char* key : {"phi", "tgx_mm2_s2", "n_samples"})
    if (!j.contains(key)) throw InputError(describe(file.string(), std::string("missing key '") + key + "' (not a stats.json?)"));
  analysis::observables_from_json(j, file.string());  // a value that is neither a number nor null names its key
  return {label.empty() ? path.string() : label, std::move(j), file.string()};
}

Comparison compare_runs(const std::vector<Run>& runs) {
  if (runs.size() < 2) throw ConfigError("compare: need at least two runs, got " + std::to_string(runs.size()));
  Comparison c;
  for (const auto& r : runs) c.labels.push_back(r.label);
  std::vector<analysis::RegionStats> values;
  for (const auto& r : runs) values.push_back(analysis::observables_from_json(r.stats, r.where));
  for (const auto& o : analysis::kObservables) {
    Quantity q{std::string(o.label), std::string(o.unit), {}, {}, {}, {}};
    for (const auto& v : values) {
      q.value.push_back(v.*o.value);
      q.stderr_.push_back(o.stderr_ ? v.*o.stderr_ : std::nullopt);
    }
    for (std::size_t k = 1; k < runs.size(); ++k) {
      std::optional<double> diff, z;
      if (q.value[k] && q.value[0]) {
        diff = *q.value[k] - *q.value[0];
        if (q.stderr_[k] && q.stderr_[0]) {
          const double s = std::hypot(*q.stderr_[k], *q.stderr_[0]);
          if (s > 0) z = *diff / s;
        }
      }
      q.diff.push_back(diff);
      q.z.push_back(z);
    }
    c.quantities.push_back(std::move(q));
  }
  for (const char* comp : {"vx", "vy"}) {
    PdfDistance pd{comp, {}};
    const auto ref = pdf_of(runs[0].stats, std::string("pdf_") + comp);
    for (std::size_t k = 1; k < runs.size(); ++k) {
      const auto other = pdf_of(runs[k].stats, std::string("pdf_") + comp);
      pd.ks.push_back(ref && other ? kolmogorov(*ref, *other) : std::nullopt);
    }
    c.pdfs.push_back(std::move(pd));
  }
  // Like with like: flag differences in region or velocity method between runs.
  for (std::size_t k = 1; k < runs.size(); ++k) {
    for (const char* key : {"region_mm", "method"}) {
      const auto& a = runs[0].stats;
      const auto& b = runs[k].stats;
      if (a.contains(key) && b.contains(key) && a[key] != b[key])
        c.notes.push_back(std::string(key) + " differs between '" + runs[0].label + "' and '" + runs[k].label + "'");
    }
  }
  return c;
}

nlohmann::json to_json(const Comparison& c) {
  nlohmann::json j;
  j["labels"] = c.labels;
  j["reference"] = c.labels.front();
  for (const auto& q : c.quantities) {
    nlohmann::json e;
    e["unit"] = q.unit;
    for (std::size_t k = 0; k < q.value.size(); ++k) {
      e["value"].push_back(json_or_null(q.value[k]));
      e["stderr"].push_back(json_or_null(q.stderr_[k]));
    }
    for (std::size_t k = 0; k < q.diff.size(); ++k) {
      e["diff_vs_reference"].push_back(json_or_null(q.diff[k]));
      e["z_vs_reference"].push_back(json_or_null(q.z[k]));
    }
    j["quantities"][q.name] = e;
  }
  for (const auto& p : c.pdfs) {
    nlohmann::json ks = nlohmann::json::array();
    for (const auto& v : p.ks) ks.push_back(json_or_null(v));
    j["pdf_kolmogorov_distance_vs_reference"][p.component] = ks;
  }
  j["notes"] = c.notes;
  return j;
}

std::string table(const Comparison& c) {
  std::ostringstream s;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-10s %-10s", "quantity", "unit");  // column layout, not number formatting
  s << buf;
  for (const auto& l : c.labels) {
    std::snprintf(buf, sizeof buf, " %24s", l.substr(0, 24).c_str());
    s << buf;
  }
  s << "   z (vs " << c.labels.front() << ")\n";
  for (const auto& q : c.quantities) {
    std::snprintf(buf, sizeof buf, "%-10s %-10s", q.name.c_str(), q.unit.c_str());
    s << buf;
    for (std::size_t k = 0; k < q.value.size(); ++k) {
      const std::string text = cell(q.value[k], 5) + (q.stderr_[k] ? " +- " + cell(q.stderr_[k], 2) : "");
      std::snprintf(buf, sizeof buf, " %24s", text.c_str());
      s << buf;
    }
    for (const auto& z : q.z) s << "   " << (z ? (*z >= 0 ? "+" : "") + format_fixed(*z, 2) : "-");
    s << "\n";
  }
  for (const auto& p : c.pdfs) {
    s << "PDF " << p.component << " Kolmogorov distance vs " << c.labels.front() << ":";
    for (const auto& v : p.ks) s << " " << (v ? format_fixed(*v, 3) : "-");
    s << "\n";
  }
  for (const auto& n : c.notes) s << "note: " << n << "\n";
  return s.str();
}

}  // namespace ptv::compare
