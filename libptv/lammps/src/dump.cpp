#include "ptv/lammps/dump.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numeric>
#include <string_view>

#include "ptv/core/error.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/inputs.hpp"
#include "ptv/core/output_dir.hpp"

namespace ptv::lammps {

namespace {

// Whitespace-separated fields of a line (views into `line`).
std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

bool parse_double(std::string_view s, double& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool parse_int(std::string_view s, std::int64_t& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

double DumpOptions::time_unit_s() const { return std::sqrt(d_mm * 1e-3 / g_m_s2); }
double DumpOptions::velocity_unit_mm_s() const { return std::sqrt(g_m_s2 * d_mm * 1e-3) * 1e3; }

DumpReader::DumpReader(const std::filesystem::path& path, const DumpOptions& options)
    : path_(path), options_(options) {
  require_positive(options.dt, "lammps dump option dt");
  require_positive(options.d_mm, "lammps dump option d_mm");
  require_positive(options.g_m_s2, "lammps dump option g_m_s2");
  if (options.frame_interval_s) require_positive(*options.frame_interval_s, "lammps dump option frame_interval_s");
  if (const auto why = unreadable_reason(path); !why.empty()) throw InputError(describe(path.string(), why));
  if (const auto why = not_regular_reason(path); !why.empty()) throw InputError(describe(path.string(), why));
  note_input(path);
  in_.open(path);
  if (!in_) throw InputError(describe(path.string(), "cannot open LAMMPS dump"));
}

// std::getline with a bound: a dump followed by 1 GB of NUL bytes (no newline)
// was one line of 1 GB (3.1 GB in all) before the reader saw it.
bool DumpReader::getline_(std::string& line) {
  constexpr std::size_t kMaxLineBytes = std::size_t{1} << 16;
  line.clear();
  auto* buf = in_.rdbuf();
  int c = buf->sbumpc();
  if (c == std::char_traits<char>::eof()) return false;
  ++line_no_;
  for (; c != std::char_traits<char>::eof() && c != '\n'; c = buf->sbumpc()) {
    if (line.size() == kMaxLineBytes) fail_("line longer than " + std::to_string(kMaxLineBytes) + " bytes (not a LAMMPS dump?)");
    line.push_back(static_cast<char>(c));
  }
  return true;
}

void DumpReader::fail_(const std::string& what) const {
  throw InputError(describe(path_.string() + ":" + std::to_string(line_no_), what));
}

// Reads the next line, which must be "ITEM: <item>..."; returns the line.
std::string DumpReader::expect_item_(const std::string& item) {
  std::string line;
  if (!getline_(line)) fail_("truncated block " + std::to_string(block_) + ": file ends before 'ITEM: " + item + "'");
  if (line.rfind("ITEM: " + item, 0) != 0) fail_("expected 'ITEM: " + item + "' (got " + quoted_text(line) + ")");
  return line;
}

void DumpReader::parse_atoms_header_(const std::string& line) {
  if (!header_.empty()) {
    if (line != header_) fail_("ATOMS columns differ from the first block's (" + quoted_text(line) + " vs '" + header_ + "')");
    return;
  }
  header_ = line;
  const auto f = split(std::string_view(line).substr(std::string_view("ITEM: ATOMS").size()));
  n_cols_ = static_cast<int>(f.size());
  for (int k = 0; k < n_cols_; ++k) {
    if (f[k] == "id") col_id_ = k;
    else if (f[k] == "x") col_x_ = k;
    else if (f[k] == "y") col_y_ = k;
    else if (f[k] == "radius") col_r_ = k;
    else if (f[k] == "vx") col_vx_ = k;
    else if (f[k] == "vy") col_vy_ = k;
  }
  for (auto [col, name] : {std::pair{col_id_, "id"}, {col_x_, "x"}, {col_y_, "y"}, {col_r_, "radius"}})
    if (col < 0)
      fail_(std::string("missing column '") + name + "' in '" + line +
            "' (needs id x y radius, optionally vx vy; unscaled coordinates)");
  if ((col_vx_ < 0) != (col_vy_ < 0)) fail_("only one of vx, vy in " + quoted_text(line) + "");
}

bool DumpReader::read_block_header_(std::int64_t& step, std::int64_t& n) {
  std::string line;
  // Skip blank lines between blocks; a clean end of file ends the dump.
  do {
    if (!getline_(line)) return false;
  } while (split(line).empty());
  if (line.rfind("ITEM: TIMESTEP", 0) != 0) fail_("expected 'ITEM: TIMESTEP' (got " + quoted_text(line) + ")");

  if (!getline_(line)) fail_("truncated block " + std::to_string(block_) + ": no timestep value");
  {
    const auto f = split(line);
    if (f.size() != 1 || !parse_int(f[0], step) || step < 0) fail_("bad timestep " + quoted_text(line) + "");
  }
  if (step <= last_step_) fail_("timestep " + std::to_string(step) + " does not increase (previous " +
                                std::to_string(last_step_) + ")");

  expect_item_("NUMBER OF ATOMS");
  if (!getline_(line)) fail_("truncated block " + std::to_string(block_) + ": no atom count");
  {
    const auto f = split(line);
    if (f.size() != 1 || !parse_int(f[0], n) || n < 0) fail_("bad atom count " + quoted_text(line) + "");
  }

  expect_item_("BOX BOUNDS");
  for (int k = 0; k < 3; ++k) {  // 3 lines even in 2D; not used (the frame is fixed by the floor and axis)
    if (!getline_(line)) fail_("truncated block " + std::to_string(block_) + ": box bounds");
    const auto f = split(line);
    double v = 0;
    if (f.size() < 2 || !parse_double(f[0], v) || !parse_double(f[1], v))
      fail_("bad box bounds line " + quoted_text(line) + "");
  }

  parse_atoms_header_(expect_item_("ATOMS"));
  return true;
}

void DumpReader::read_atoms_(std::int64_t n, DumpFrame& frame) {
  const std::int64_t step = frame.step;
  std::string line;
  const double d = options_.d_mm;
  const double vu = options_.velocity_unit_mm_s();
  const bool vel = has_velocities();
  frame.points.clear();
  frame.vx_mm_s.clear();
  frame.vy_mm_s.clear();
  // The count is only a claim ("1e15 atoms"): reserve a bounded amount, let the rows prove the rest.
  frame.points.reserve(static_cast<std::size_t>(std::min<std::int64_t>(n, 1 << 16)));
  for (std::int64_t a = 0; a < n; ++a) {
    if (!getline_(line))
      fail_("truncated block " + std::to_string(block_) + " (step " + std::to_string(step) + "): " +
            std::to_string(a) + " of " + std::to_string(n) + " atoms before the end of file");
    if (line.rfind("ITEM:", 0) == 0)
      fail_("wrong atom count in block " + std::to_string(block_) + " (step " + std::to_string(step) + "): " + quoted_text(line) +
            " after " + std::to_string(a) + " of the " + std::to_string(n) + " atoms announced");
    const auto f = split(line);
    if (static_cast<int>(f.size()) != n_cols_)
      fail_(std::to_string(f.size()) + " columns where the ATOMS header has " + std::to_string(n_cols_) + " ('" +
            line + "')");
    auto number = [&](int col, const char* name) {
      double v = 0;
      if (!parse_double(f[col], v) || !std::isfinite(v))
        fail_(std::string("column ") + name + " is not a finite number ('" + std::string(f[col]) + "')");
      return v;
    };
    std::int64_t id = 0;
    if (!parse_int(f[col_id_], id) || id < 0) fail_("bad atom id '" + std::string(f[col_id_]) + "'");
    TrajectoryPoint p;
    p.frame = block_;
    p.time_s = frame.time_s;
    p.id = id;
    p.x_mm = number(col_x_, "x") * d;
    p.y_mm = -number(col_y_, "y") * d;  // LAMMPS y up -> physical y down
    p.r_mm = number(col_r_, "radius") * d;
    if (p.r_mm <= 0) fail_("radius must be > 0 ('" + std::string(f[col_r_]) + "')");
    frame.points.push_back(p);
    if (vel) {
      frame.vx_mm_s.push_back(number(col_vx_, "vx") * vu);
      frame.vy_mm_s.push_back(-number(col_vy_, "vy") * vu);
    }
  }
}

namespace {

// Rows sorted by id (dump_modify sort id does it; otherwise sort, velocities alongside).
void sort_by_id(DumpFrame& frame, bool velocities) {
  const auto by_id = [](const TrajectoryPoint& a, const TrajectoryPoint& b) { return a.id < b.id; };
  if (std::is_sorted(frame.points.begin(), frame.points.end(), by_id)) return;
  std::vector<std::size_t> order(frame.points.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return frame.points[a].id < frame.points[b].id; });
  auto permute = [&](auto& v) {
    auto copy = v;
    for (std::size_t k = 0; k < order.size(); ++k) v[k] = copy[order[k]];
  };
  permute(frame.points);
  if (velocities) {
    permute(frame.vx_mm_s);
    permute(frame.vy_mm_s);
  }
}

}  // namespace

bool DumpReader::next(DumpFrame& frame) {
  std::int64_t step = 0, n = 0;
  if (!read_block_header_(step, n)) return false;
  frame.step = step;
  frame.time_s = static_cast<double>(step) * options_.dt * options_.time_unit_s();
  read_atoms_(n, frame);
  sort_by_id(frame, has_velocities());
  for (std::size_t k = 1; k < frame.points.size(); ++k)
    if (frame.points[k].id == frame.points[k - 1].id)
      fail_("atom id " + std::to_string(frame.points[k].id) + " twice in block " + std::to_string(block_) +
            " (step " + std::to_string(step) + ")");
  last_step_ = step;
  ++block_;
  return true;
}

Trajectories read_dump(const std::filesystem::path& path, const DumpOptions& options) {
  DumpReader reader(path, options);
  Trajectories t;
  DumpFrame f;
  std::vector<std::int64_t> steps;
  bool vel = false;
  while (reader.next(f)) {
    vel = reader.has_velocities();
    steps.push_back(f.step);
    t.points.insert(t.points.end(), f.points.begin(), f.points.end());
    if (vel) {
      t.vx_instantaneous_mm_s.insert(t.vx_instantaneous_mm_s.end(), f.vx_mm_s.begin(), f.vx_mm_s.end());
      t.vy_instantaneous_mm_s.insert(t.vy_instantaneous_mm_s.end(), f.vy_mm_s.begin(), f.vy_mm_s.end());
    }
  }
  if (steps.empty()) throw InputError(describe(path.string(), "no dump block (empty LAMMPS dump)"));
  if (options.frame_interval_s) {
    t.frame_interval_s = *options.frame_interval_s;
  } else if (steps.size() >= 2) {
    t.frame_interval_s = static_cast<double>(steps[1] - steps[0]) * options.dt * options.time_unit_s();
  } else {
    throw InputError(describe(path.string(), "one frame only: the frame interval cannot be derived (give it)"));
  }
  t.info.source_kind = "lammps";
  t.info.source = path.string();
  t.info.extra = {{"dt", options.dt},
                  {"d_mm", options.d_mm},
                  {"g_m_s2", options.g_m_s2},
                  {"t_unit_s", options.time_unit_s()},
                  {"v_unit_mm_s", options.velocity_unit_mm_s()},
                  {"frames", steps.size()},
                  {"first_step", steps.front()},
                  {"last_step", steps.back()},
                  {"velocity_instantaneous", vel ? "LAMMPS velocities at the dump instant, NOT camera-comparable"
                                                 : "absent"}};
  validate(t, path.string());
  return t;
}

}  // namespace ptv::lammps
