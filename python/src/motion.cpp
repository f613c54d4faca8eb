// ptv.imsd, ptv.emsd, ptv.compute_drift, ptv.subtract_drift: a table's columns
// (frame, particle and two position columns) into ptv::analysis (msd.hpp) and
// the results out as columns; python/ptv/__init__.py shapes them as trackpy does.
#include "motion.hpp"

#include <cmath>
#include <limits>

#include "convert.hpp"
#include "ptv/analysis/msd.hpp"
#include "ptv/core/error.hpp"

namespace ptvpy {

namespace {

namespace an = ptv::analysis;

// The rows of `columns` as positions; x_name, y_name name the position columns.
std::vector<an::TrackPosition> positions_of(py::dict columns, const std::string& x_name, const std::string& y_name,
                                            const std::string& source) {
  const Columns c(columns, source);
  const auto frame = c.integers("frame", std::numeric_limits<std::int64_t>::min());
  const auto id = c.integers("particle", 0);
  const auto x = c.numbers(x_name.c_str()), y = c.numbers(y_name.c_str());
  std::vector<an::TrackPosition> p(frame.size());
  for (std::size_t k = 0; k < p.size(); ++k) p[k] = {frame[k], id[k], x[k], y[k]};
  return p;
}

an::MsdOptions msd_options(Flags& f) {
  an::MsdOptions o;
  const auto max_lag = f.integer("max_lagtime").value_or(100);
  if (max_lag < 1) throw ptv::ConfigError(ptv::describe("max_lagtime", "must be >= 1 frame (" + std::to_string(max_lag) + ")"));
  o.max_lag_frames = max_lag;
  const auto fps = f.number("fps");
  if (!fps) throw std::logic_error("ptv extension: msd without fps");
  o.frame_interval_s = 1.0 / ptv::require_positive(*fps, "fps");
  if (auto mpp = f.number("mpp")) o.length_scale = ptv::require_positive(*mpp, "mpp");
  f.done();
  return o;
}

void put_moments(py::dict& out, const std::vector<an::LagMoments>& m) {
  std::vector<std::int64_t> lag, n;
  std::vector<double> lag_s, dx, dy, dx2, dy2, msd;
  for (const auto& r : m) {
    lag.push_back(r.lag_frames), n.push_back(r.n_pairs), lag_s.push_back(r.lag_s);
    dx.push_back(r.mean_dx), dy.push_back(r.mean_dy), dx2.push_back(r.mean_dx2), dy2.push_back(r.mean_dy2);
    msd.push_back(r.msd());
  }
  out["lag_frames"] = array_of(lag), out["lag_s"] = array_of(lag_s), out["n_pairs"] = array_of(n);
  out["mean_dx"] = array_of(dx), out["mean_dy"] = array_of(dy);
  out["mean_dx2"] = array_of(dx2), out["mean_dy2"] = array_of(dy2), out["msd"] = array_of(msd);
}

// Per track (ensemble false: a long table, one row per track and lag) or the ensemble.
py::dict msd(py::dict columns, const std::string& x_name, const std::string& y_name, const std::string& source,
             py::dict flags, bool ensemble) {
  Flags f(flags);
  const auto o = msd_options(f);
  auto p = positions_of(columns, x_name, y_name, source);
  std::vector<an::TrackMsd> tracks;
  std::vector<an::EnsembleLag> e;
  {
    py::gil_scoped_release release;
    tracks = an::individual_msd(std::move(p), o, source);
    if (ensemble) e = an::ensemble_msd(tracks);
  }
  py::dict out;
  std::vector<an::LagMoments> rows;
  if (!ensemble) {
    std::vector<std::int64_t> ids;
    for (const auto& t : tracks)
      for (const auto& m : t.lags) rows.push_back(m), ids.push_back(t.id);
    out["particle"] = array_of(ids);
  } else {
    std::vector<std::int64_t> n_tracks;
    std::vector<double> stderr_;
    for (const auto& r : e) {
      rows.push_back(r.moments), n_tracks.push_back(r.n_tracks);
      stderr_.push_back(r.msd_stderr.value_or(std::numeric_limits<double>::quiet_NaN()));
    }
    out["n_tracks"] = array_of(n_tracks), out["msd_stderr"] = array_of(stderr_);
  }
  put_moments(out, rows);
  return out;
}

py::dict drift(py::dict columns, const std::string& x_name, const std::string& y_name, const std::string& source,
               int smoothing) {
  auto p = positions_of(columns, x_name, y_name, source);
  std::vector<an::DriftRow> d;
  {
    py::gil_scoped_release release;
    d = an::compute_drift(std::move(p), smoothing, source);
  }
  std::vector<std::int64_t> frame, n;
  std::vector<double> x, y;
  for (const auto& r : d) frame.push_back(r.frame), x.push_back(r.x), y.push_back(r.y), n.push_back(r.n_pairs);
  py::dict out;
  out["frame"] = array_of(frame), out["x"] = array_of(x), out["y"] = array_of(y), out["n_pairs"] = array_of(n);
  return out;
}

// The positions of `columns` less the drift (frame, x, y columns of `drift`), in row order.
py::dict subtract(py::dict columns, const std::string& x_name, const std::string& y_name, const std::string& source,
                  py::dict drift_columns) {
  auto p = positions_of(columns, x_name, y_name, source);
  const Columns c(drift_columns, "drift");
  const auto frame = c.integers("frame", std::numeric_limits<std::int64_t>::min());
  const auto x = c.numbers("x"), y = c.numbers("y");
  std::vector<an::DriftRow> d(frame.size());
  for (std::size_t k = 0; k < d.size(); ++k) {
    if (k > 0 && frame[k] <= frame[k - 1])
      throw ptv::InputError(ptv::describe("drift", "frames must increase (row " + std::to_string(k) + ": frame " +
                                                       std::to_string(frame[k]) + " after " + std::to_string(frame[k - 1]) + ")"));
    d[k] = {frame[k], x[k], y[k], 0};
  }
  const auto q = an::subtract_drift(std::move(p), d);
  std::vector<double> qx, qy;
  for (const auto& r : q) qx.push_back(r.x), qy.push_back(r.y);
  py::dict out;
  out["x"] = array_of(qx), out["y"] = array_of(qy);
  return out;
}

}  // namespace

void register_motion(py::module_& m) {
  m.def("msd", &msd, py::arg("columns"), py::arg("x_name"), py::arg("y_name"), py::arg("source"), py::arg("flags"),
        py::arg("ensemble"));
  m.def("drift", &drift, py::arg("columns"), py::arg("x_name"), py::arg("y_name"), py::arg("source"),
        py::arg("smoothing"));
  m.def("subtract_drift", &subtract, py::arg("columns"), py::arg("x_name"), py::arg("y_name"), py::arg("source"),
        py::arg("drift"));
}

}  // namespace ptvpy
