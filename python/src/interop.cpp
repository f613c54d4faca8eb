#include "interop.hpp"

#include <filesystem>
#include <map>
#include <regex>

#include "ptv/core/error.hpp"

namespace ptvpy {

py::object missing_file_error_type;

PythonProgress::PythonProgress(bool quiet) {
  reporter_ = quiet ? py::none() : py::module_::import("ptv._progress").attr("Reporter")();
}

PythonProgress::~PythonProgress() {
  if (reporter_.is_none()) return;
  try {
    reporter_.attr("close")();
  } catch (py::error_already_set& e) {
    e.discard_as_unraisable("ptv progress");
  }
}

ptv::ProgressObserver PythonProgress::observer() {
  return [this](const ptv::ProgressEvent& e) { report(e); };
}

void PythonProgress::report(const ptv::ProgressEvent& e) {
  const auto now = std::chrono::steady_clock::now();
  if (!e.finished && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // KeyboardInterrupt, raised by the caller
  if (reporter_.is_none() || !e.enabled) return;
  try {
    reporter_(e.label, e.done, e.total, e.unit, e.finished);
  } catch (py::error_already_set& err) {  // a broken display must not stop the job
    err.discard_as_unraisable("ptv progress");
    reporter_ = py::none();
  }
}

ArraySource::ArraySource(std::vector<cv::Mat> images, std::vector<std::int64_t> frame_numbers, std::string name,
                         const ptv::io::FrameSourceOptions& options)
    : images_(std::move(images)), numbers_(std::move(frame_numbers)), name_(std::move(name)) {
  if (images_.empty()) throw ptv::InputError(ptv::describe(name_, "no frames"));
  if (images_.size() != numbers_.size()) throw std::logic_error("ArraySource: one frame number per image");
  const auto& sel = options.selection;
  for (std::size_t k = 0; k < images_.size(); ++k) {
    const auto& m = images_[k];
    if (m.size() != images_[0].size() || m.type() != images_[0].type())
      throw ptv::InputError(ptv::describe(name_ + "[" + std::to_string(k) + "]",
                                          "frames differ in size or type from the first frame (" +
                                              std::to_string(m.cols) + " x " + std::to_string(m.rows) + ")"));
    if (k > 0 && numbers_[k] <= numbers_[k - 1])
      throw ptv::InputError(ptv::describe(name_, "frame numbers must increase (" + std::to_string(numbers_[k - 1]) +
                                                     " then " + std::to_string(numbers_[k]) + ")"));
    const auto n = numbers_[k];
    if (n >= sel.first && (!sel.last || n <= *sel.last) && (n - sel.first) % sel.step == 0) selected_.push_back(k);
  }
  info_.width = images_[0].cols;
  info_.height = images_[0].rows;
  info_.bit_depth = images_[0].depth() == CV_8U ? 8 : 16;
  info_.frame_count = static_cast<std::int64_t>(selected_.size());
  info_.kind = "arrays";
  info_.description = name_ + ": " + std::to_string(images_.size()) + " frames of " + std::to_string(info_.width) +
                      " x " + std::to_string(info_.height) + " px, " + std::to_string(info_.bit_depth) + " bit";
}

bool ArraySource::next(ptv::io::Frame& out) {
  if (next_ >= selected_.size()) return false;
  const std::size_t k = selected_[next_++];
  out.index = numbers_[k];
  out.image = images_[k];
  out.origin = name_ + "[" + std::to_string(k) + "]";
  return true;
}

std::string keyword_message(const std::string& message) {
  // Keys whose keyword is spelt differently, or is a switch (keyword=True).
  static const std::map<std::string, std::string> special = {
      {"overwrite", "overwrite=True"},     {"quiet", "quiet=True"}, {"auto_scale", "auto_scale=True"},
      {"recalibrate", "recalibrate=True"}, {"frame_size_px", "frame_size="}};
  // The library's option references ("`exit_px` X,Y", "`fps` 500", "`overwrite`"), and the
  // flags of messages that still spell the command's ("--exit-px X,Y").
  static const std::regex flag(
      R"((?:`([a-z][a-z0-9_]*)`|--([a-z][a-z0-9-]*))(?: ([A-Z]),([A-Z])| ([0-9][0-9.e+-]*))?)");
  std::string out;
  auto it = std::sregex_iterator(message.begin(), message.end(), flag);
  std::size_t pos = 0;
  for (; it != std::sregex_iterator(); ++it) {
    const auto& m = *it;
    out += message.substr(pos, static_cast<std::size_t>(m.position()) - pos);
    std::string name = m[1].matched ? m[1].str() : m[2].str();
    for (auto& ch : name) ch = ch == '-' ? '_' : ch;
    const auto end = static_cast<std::size_t>(m.position() + m.length());
    // "`mode`: 'quick': ..." names the setting: the bare keyword, "mode: ...".
    const bool named = !m[3].matched && !m[5].matched && end < message.size() && message[end] == ':';
    std::string keyword = name == "frame_size_px" ? "frame_size" : name;
    if (!named) {
      const auto s = special.find(name);
      keyword = s != special.end() ? s->second : keyword + "=";
    }
    if (m[3].matched) keyword += "(" + m[3].str() + ", " + m[4].str() + ")";
    if (m[5].matched) keyword += m[5].str();
    out += keyword;
    pos = end;
  }
  return out + message.substr(pos);
}

void require_exists(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) return;
  PyErr_SetString(missing_file_error_type.ptr(), ptv::describe(path, "no such file or folder").c_str());
  throw py::error_already_set();
}

}  // namespace ptvpy
