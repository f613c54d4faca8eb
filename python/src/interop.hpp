#pragma once
// What the extension adds so that the library behaves as Python users expect:
// progress shown by ptv._progress (tqdm or logging) and Ctrl-C honoured during
// long calls; frames handed over as numpy arrays; messages that name
// command-line flags re-spelt as keyword arguments.
#include <pybind11/pybind11.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "ptv/core/progress.hpp"
#include "ptv/io/frames.hpp"

namespace ptvpy {

namespace py = pybind11;

/// One call's progress. Made and destroyed with the GIL held; install() on
/// the calling thread while the GIL is released. Each report (at most every
/// 0.1 s, and at the end of each stage) takes the GIL, runs Python's signal
/// handlers (Ctrl-C raises KeyboardInterrupt out of the library call, which
/// unwinds: staging folders are removed) and, unless quiet, hands the numbers
/// to ptv._progress.Reporter.
class PythonProgress {
 public:
  explicit PythonProgress(bool quiet);
  ~PythonProgress();
  /// The observer for ptv::ScopedProgressObserver.
  ptv::ProgressObserver observer();

 private:
  void report(const ptv::ProgressEvent& e);
  py::object reporter_;
  std::chrono::steady_clock::time_point last_{};
};

/// Frames already in memory (converted from numpy with the GIL held), read as
/// a frame source: the selection applies to their frame numbers.
class ArraySource : public ptv::io::FrameSource {
 public:
  ArraySource(std::vector<cv::Mat> images, std::vector<std::int64_t> frame_numbers, std::string name,
              const ptv::io::FrameSourceOptions& options);
  const ptv::io::FrameSourceInfo& info() const override { return info_; }
  bool next(ptv::io::Frame& out) override;

 private:
  std::vector<cv::Mat> images_;
  std::vector<std::int64_t> numbers_;
  std::vector<std::size_t> selected_;
  std::size_t next_ = 0;
  std::string name_;
  ptv::io::FrameSourceInfo info_;
};

/// A library message as Python spells it: its option references (ptv::option) and any
/// command flags as keywords: "`exit_px` X,Y" -> "exit_px=(X, Y)", "`overwrite`" ->
/// "overwrite=True", "`t_min_s`" -> "t_min_s=", "`mode`: ..." -> "mode: ..." (and "--exit-px X,Y" alike).
std::string keyword_message(const std::string& message);

/// Throws the MissingFileError of the module ("PATH: no such file or folder")
/// unless `path` exists: Python's FileNotFoundError for a missing input.
void require_exists(const std::string& path);

/// Set by the module: raised by require_exists and for library messages that say a file is missing.
extern py::object missing_file_error_type;

}  // namespace ptvpy
