// A folder of image files read in natural numeric order, one at a time.
#include <algorithm>
#include <cctype>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "frame_sources.hpp"
#include "jpeg.hpp"
#include "ptv/core/error.hpp"

namespace ptv::io::detail {
namespace {

namespace fs = std::filesystem;

std::string lower_extension(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

bool is_image_name(const fs::path& p) {
  const std::string ext = lower_extension(p);
  static const char* kinds[] = {".png", ".tif", ".tiff", ".bmp", ".jpg", ".jpeg"};
  return std::any_of(std::begin(kinds), std::end(kinds), [&](const char* k) { return ext == k; });
}

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

int bits_of(int depth) { return depth == CV_8U ? 8 : 16; }

class ImageFolder final : public FrameSource {
 public:
  // `files`: in frame order, not empty; `where` names the folder (or the file).
  ImageFolder(std::vector<fs::path> files, const fs::path& folder, const FrameSourceOptions& o)
      : channel_(check_channel(o.channel)), skip_bad_(o.on_bad_frame == OnBadFrame::skip), files_(std::move(files)) {

    plan_ = plan_selection(o.selection, static_cast<std::int64_t>(files_.size()), folder.string());
    next_index_ = plan_.first;
    // The first readable selected image fixes size and depth for the whole sequence.
    while (!load_or_skip(next_index_, first_)) {
      next_index_ += plan_.step;
      if (next_index_ > *plan_.last)
        throw InputError(describe(folder.string(), "every selected image is unreadable (" +
                                                       std::to_string(skipped_.size()) + " skipped; first: " +
                                                       skipped_.front().origin + ": " + skipped_.front().reason + ")"));
    }
    first_name_ = files_[static_cast<std::size_t>(next_index_)].filename().string();
    info_.kind = files_.size() == 1 && !fs::is_directory(folder) ? "image" : "image-folder";
    info_.width = first_.cols;
    info_.height = first_.rows;
    info_.bit_depth = bits_of(first_.depth());
    info_.frame_count = plan_.count;
    info_.last_origin = files_[static_cast<std::size_t>(plan_.first + (plan_.count - 1) * plan_.step)].filename().string();
    info_.description = folder.string() + ": " + std::to_string(files_.size()) + (files_.size() == 1 ? " image, " : " images, ") +
                        size_text(first_.cols, first_.rows) + ", " + std::to_string(info_.bit_depth) + "-bit, first " +
                        files_.front().filename().string() + ", last " + files_.back().filename().string();
    have_first_ = true;
  }

  const FrameSourceInfo& info() const override { return info_; }

  bool next(Frame& out) override {
    cv::Mat image;
    if (have_first_) {
      image = first_;
      have_first_ = false;
      first_.release();
    } else {
      for (;;) {
        if (next_index_ > *plan_.last) return false;
        if (load_or_skip(next_index_, image)) break;
        next_index_ += plan_.step;
      }
      const auto& file = files_[static_cast<std::size_t>(next_index_)];
      if (image.cols != info_.width || image.rows != info_.height)
        throw InputError(describe(file.string(), "image is " + size_text(image.cols, image.rows) +
                                                     " but the first image (" + first_name_ + ") is " +
                                                     size_text(info_.width, info_.height)));
      if (bits_of(image.depth()) != info_.bit_depth)
        throw InputError(describe(file.string(), "image is " + std::to_string(bits_of(image.depth())) +
                                                     "-bit but the first image (" + first_name_ + ") is " +
                                                     std::to_string(info_.bit_depth) + "-bit (mixed bit depth)"));
    }
    out.index = next_index_;
    out.image = image;
    out.origin = files_[static_cast<std::size_t>(next_index_)].filename().string();
    next_index_ += plan_.step;
    return true;
  }

 private:
  // Loads file `index` into `image`; false when it is unreadable and bad
  // frames are skipped (recorded in skipped_), InputError when they are not.
  bool load_or_skip(std::int64_t index, cv::Mat& image) {
    const auto& file = files_[static_cast<std::size_t>(index)];
    try {
      image = load(file);
      return true;
    } catch (const InputError& e) {
      if (!skip_bad_) throw;
      std::string reason = e.what();
      const std::string prefix = file.string() + ": ";
      if (reason.rfind(prefix, 0) == 0) reason.erase(0, prefix.size());
      skipped_.push_back({index, file.filename().string(), reason});
      return false;
    }
  }

  cv::Mat load(const fs::path& file) const {
    cv::Mat raw;
    const std::string ext = lower_extension(file);
    try {
      // JPEG through libjpeg directly: imread accepts damaged data with only a warning on stderr.
      raw = (ext == ".jpg" || ext == ".jpeg") ? read_jpeg_strict(file) : cv::imread(file.string(), cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception& e) {
      throw InputError(describe(file.string(), std::string("cannot read image: ") + e.what()));
    }
    if (raw.empty()) throw InputError(describe(file.string(), "cannot read image (corrupt or unsupported format)"));
    if (raw.depth() != CV_8U && raw.depth() != CV_16U)
      throw InputError(describe(file.string(), "unsupported pixel type (only 8-bit and 16-bit unsigned images)"));
    try {
      return to_single_channel(raw, channel_);
    } catch (const InputError& e) {
      throw InputError(describe(file.string(), e.what()));
    }
  }

  std::string channel_;
  bool skip_bad_ = false;
  std::vector<fs::path> files_;
  SelectionPlan plan_;
  std::int64_t next_index_ = 0;
  cv::Mat first_;
  std::string first_name_;
  bool have_first_ = false;
  FrameSourceInfo info_;
};

}  // namespace

bool is_image_file(const std::filesystem::path& p) { return is_image_name(p); }

std::unique_ptr<FrameSource> open_image_folder(const std::filesystem::path& folder, const FrameSourceOptions& o) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const auto name = it->path().filename().string();
    if (name.empty() || name[0] == '.') continue;  // hidden files (editor, OS droppings)
    if (!it->is_regular_file(ec) || !is_image_name(it->path())) continue;
    files.push_back(it->path());
  }
  if (ec) throw InputError(describe(folder.string(), "cannot list folder: " + ec.message()));
  if (files.empty())
    throw InputError(describe(folder.string(), "no image files (png, tif, tiff, bmp, jpg, jpeg) in this folder"));
  std::sort(files.begin(), files.end(),
            [](const fs::path& a, const fs::path& b) { return natural_less(a.filename().string(), b.filename().string()); });
  return std::make_unique<ImageFolder>(std::move(files), folder, o);
}

std::unique_ptr<FrameSource> open_image_file(const std::filesystem::path& file, const FrameSourceOptions& o) {
  return std::make_unique<ImageFolder>(std::vector<fs::path>{file}, file, o);
}

}  // namespace ptv::io::detail
