#include "ptv/analysis/named_arrays.hpp"

#include "ptv/analysis/observables.hpp"

namespace ptv::analysis {
namespace {

void scalar(std::vector<NamedArray>& out, const std::string& name, const std::optional<double>& v,
            const std::string& unit) {
  if (v) out.push_back({"observables/" + name, {*v}, {}, unit});
}

template <class T>
std::vector<double> as_doubles(const std::vector<T>& v) {
  return std::vector<double>(v.begin(), v.end());
}

void histogram(std::vector<NamedArray>& out, const std::string& name, const Histogram& h) {
  const std::string base = "observables/" + name + "/";
  out.push_back({base + "edges_mm_s", h.edges_mm_s, {h.edges_mm_s.size()}, "mm s-1"});
  out.push_back({base + "counts", as_doubles(h.counts), {h.counts.size()}, "1"});
  if (!h.density.empty()) out.push_back({base + "density", h.density, {h.density.size()}, "s mm-1"});
  if (!h.density_stderr.empty())
    out.push_back({base + "density_stderr", h.density_stderr, {h.density_stderr.size()}, "s mm-1"});
}

}  // namespace

std::vector<NamedArray> region_arrays(const RegionStats& s) {
  std::vector<NamedArray> out;
  for (const auto& o : kObservables) {
    scalar(out, std::string(o.key), s.*o.value, std::string(o.unit));
    if (o.stderr_) scalar(out, std::string(o.stderr_key), s.*o.stderr_, std::string(o.unit));
  }
  scalar(out, "n_samples", static_cast<double>(s.n_samples), "1");
  scalar(out, "n_frames", static_cast<double>(s.n_frames), "1");
  scalar(out, "region_mm/x0", s.region_mm.x0, "mm");
  scalar(out, "region_mm/x1", s.region_mm.x1, "mm");
  scalar(out, "region_mm/y0", s.region_mm.y0, "mm");
  scalar(out, "region_mm/y1", s.region_mm.y1, "mm");
  histogram(out, "pdf_vx", s.pdf_vx);
  histogram(out, "pdf_vy", s.pdf_vy);
  if (!s.psi6_hist.counts.empty()) {  // |psi6| is a pure number: unitless edges and density
    const std::string base = "observables/psi6_hist/";
    out.push_back({base + "edges", s.psi6_hist.edges_mm_s, {s.psi6_hist.edges_mm_s.size()}, "1"});
    out.push_back({base + "counts", as_doubles(s.psi6_hist.counts), {s.psi6_hist.counts.size()}, "1"});
    out.push_back({base + "density", s.psi6_hist.density, {s.psi6_hist.density.size()}, "1"});
  }
  if (s.alternation && !s.alternation->bin_start_s.empty()) {
    const auto& a = *s.alternation;
    const std::string base = "observables/alternation/";
    out.push_back({base + "bin_start_s", a.bin_start_s, {a.bin_start_s.size()}, "s"});
    out.push_back({base + "share_left", a.share_left, {a.share_left.size()}, "1"});
    out.push_back({base + "left", as_doubles(a.left), {a.left.size()}, "1"});
    out.push_back({base + "right", as_doubles(a.right), {a.right.size()}, "1"});
    if (!a.switch_times_s.empty())
      out.push_back({base + "switch_times_s", a.switch_times_s, {a.switch_times_s.size()}, "s"});
    if (!a.dwell_s.empty()) out.push_back({base + "dwell_s", a.dwell_s, {a.dwell_s.size()}, "s"});
  }
  out.push_back({"observables/frames", as_doubles(s.frames), {s.frames.size()}, "1"});
  out.push_back({"observables/phi_per_frame", s.phi_per_frame, {s.phi_per_frame.size()}, "1"});
  return out;
}

std::vector<NamedArray> field_arrays(const VelocityField& f) {
  std::vector<NamedArray> out;
  const std::string base = "observables/field/";
  std::vector<double> xe, ye;
  for (std::size_t i = 0; i <= f.nx; ++i) xe.push_back(f.x0_mm + static_cast<double>(i) * f.bin_mm);
  for (std::size_t i = 0; i <= f.ny; ++i) ye.push_back(f.y0_mm + static_cast<double>(i) * f.bin_mm);
  out.push_back({base + "x_edges_mm", xe, {xe.size()}, "mm"});
  out.push_back({base + "y_edges_mm", ye, {ye.size()}, "mm"});
  const std::vector<std::size_t> shape{f.ny, f.nx};
  out.push_back({base + "count", as_doubles(f.count), shape, "1"});
  out.push_back({base + "mean_vx_mm_s", f.mean_vx_mm_s, shape, "mm s-1"});
  out.push_back({base + "mean_vy_mm_s", f.mean_vy_mm_s, shape, "mm s-1"});
  out.push_back({base + "tgx_mm2_s2", f.tgx_mm2_s2, shape, "mm+2 s-2"});
  out.push_back({base + "tgy_mm2_s2", f.tgy_mm2_s2, shape, "mm+2 s-2"});
  out.push_back({base + "phi", f.phi, shape, "1"});
  return out;
}

}  // namespace ptv::analysis
