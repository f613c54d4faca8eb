// A folder of image files read one at a time, in the order of the frame
// numbers their names carry (natural numeric order when not every name has one).
#include <algorithm>
#include <cctype>
#include <optional>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "frame_sources.hpp"
#include "jpeg.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/output_dir.hpp"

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

// The frame number a file name carries: its last run of digits ("frame_000300.png"
// -> 300, "run2_0300.tif" -> 300); none when the name has no digit (or too many).
std::optional<std::int64_t> number_in(const fs::path& file) {
  const std::string stem = file.stem().string();
  const auto end = stem.find_last_of("0123456789");
  if (end == std::string::npos) return std::nullopt;
  auto begin = end;
  while (begin > 0 && std::isdigit(static_cast<unsigned char>(stem[begin - 1]))) --begin;
  const std::string digits = stem.substr(begin, end + 1 - begin);
  const auto first = digits.find_first_not_of('0');
  if (first != std::string::npos && digits.size() - first > 18) return std::nullopt;
  return std::stoll(digits);
}

// Frame numbers of a folder's files (in natural order): the numbers their
// names carry when every name carries a distinct one (the files are then put in
// that order), else the positions 0, 1, ... `how` says which, for messages.
struct Numbering {
  std::vector<std::int64_t> frames;
  std::string how;
};

Numbering number_frames(std::vector<fs::path>& files, bool folder) {
  Numbering by_position;
  for (std::size_t k = 0; k < files.size(); ++k) by_position.frames.push_back(static_cast<std::int64_t>(k));
  by_position.how = "numbered by position";
  if (!folder) return by_position;  // a single image file is frame 0
  std::vector<std::pair<std::int64_t, fs::path>> numbered;
  for (const auto& f : files) {
    const auto n = number_in(f);
    if (!n) {
      by_position.how += " (" + f.filename().string() + " has no number)";
      return by_position;
    }
    numbered.emplace_back(*n, f);
  }
  std::stable_sort(numbered.begin(), numbered.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t k = 1; k < numbered.size(); ++k)
    if (numbered[k].first == numbered[k - 1].first) {
      by_position.how += " (" + numbered[k - 1].second.filename().string() + " and " +
                         numbered[k].second.filename().string() + " carry the same number " +
                         std::to_string(numbered[k].first) + ")";
      return by_position;
    }
  Numbering by_name{{}, "numbered by their file names"};
  for (std::size_t k = 0; k < numbered.size(); ++k) {
    files[k] = numbered[k].second;
    by_name.frames.push_back(numbered[k].first);
  }
  return by_name;
}

class ImageFolder final : public FrameSource {
 public:
  // `files`: in frame order, not empty; `where` names the folder (or the file).
  ImageFolder(std::vector<fs::path> files, const fs::path& folder, const FrameSourceOptions& o)
      : channel_(check_channel(o.channel)), skip_bad_(o.on_bad_frame == OnBadFrame::skip), files_(std::move(files)) {
    const auto [numbers, numbering] = number_frames(files_, fs::is_directory(folder));
    select(o.selection, numbers, folder.string(), numbering);

    // The first readable selected image fixes size and depth for the whole sequence.
    while (!load_or_skip(next_, first_))
      if (++next_ >= picks_.size())
        throw InputError(describe(folder.string(), "every selected image is unreadable (" +
                                                       std::to_string(skipped_.size()) + " skipped; first: " +
                                                       skipped_.front().origin + ": " + skipped_.front().reason + ")"));
    first_name_ = files_[picks_[next_]].filename().string();
    info_.kind = files_.size() == 1 && !fs::is_directory(folder) ? "image" : "image-folder";
    info_.width = first_.cols;
    info_.height = first_.rows;
    info_.bit_depth = bits_of(first_.depth());
    info_.frame_count = static_cast<std::int64_t>(picks_.size());
    info_.last_origin = files_[picks_.back()].filename().string();
    info_.description = folder.string() + ": " + std::to_string(files_.size()) + (files_.size() == 1 ? " image, " : " images, ") +
                        size_text(first_.cols, first_.rows) + ", " + std::to_string(info_.bit_depth) + "-bit, first " +
                        files_.front().filename().string() + ", last " + files_.back().filename().string();
    if (files_.size() > 1) info_.description += ", frames " + numbering;
    have_first_ = true;
  }

  const FrameSourceInfo& info() const override { return info_; }

  bool next(Frame& out) override {
    if (next_ >= picks_.size()) return false;
    cv::Mat image;
    if (have_first_) {
      image = first_;
      have_first_ = false;
      first_.release();
    } else {
      while (!load_or_skip(next_, image))
        if (++next_ >= picks_.size()) return false;
      const auto& file = files_[picks_[next_]];
      if (image.cols != info_.width || image.rows != info_.height)
        throw InputError(describe(file.string(), "image is " + size_text(image.cols, image.rows) +
                                                     " but the first image (" + first_name_ + ") is " +
                                                     size_text(info_.width, info_.height)));
      if (bits_of(image.depth()) != info_.bit_depth)
        throw InputError(describe(file.string(), "image is " + std::to_string(bits_of(image.depth())) +
                                                     "-bit but the first image (" + first_name_ + ") is " +
                                                     std::to_string(info_.bit_depth) + "-bit (mixed bit depth)"));
    }
    out.index = frames_[next_];
    out.image = image;
    out.origin = files_[picks_[next_]].filename().string();
    ++next_;
    return true;
  }

 private:
  // Loads the selected file `pick` into `image`; false when it is unreadable and bad
  // frames are skipped (recorded in skipped_), InputError when they are not.
  bool load_or_skip(std::size_t pick, cv::Mat& image) {
    const auto& file = files_[picks_[pick]];
    try {
      image = load(file);
      return true;
    } catch (const InputError& e) {
      if (!skip_bad_) throw;
      std::string reason = e.what();
      const std::string prefix = file.string() + ": ";
      if (reason.rfind(prefix, 0) == 0) reason.erase(0, prefix.size());
      skipped_.push_back({frames_[pick], file.filename().string(), reason});
      return false;
    }
  }

  cv::Mat load(const fs::path& file) const {
    cv::Mat raw;
    // By content, not by name: a damaged JPEG named .png would pass imread half grey.
    const ImageHeader header = read_image_header(file);
    try {
      // JPEG through libjpeg directly: imread accepts damaged data with only a warning on stderr.
      raw = header.format == "jpeg" ? read_jpeg_strict(file) : cv::imread(file.string(), cv::IMREAD_UNCHANGED);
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

  // Selection by frame number: first, first + step, ... up to last (inclusive).
  void select(const FrameSelection& s, const std::vector<std::int64_t>& numbers, const std::string& where,
              const std::string& numbering) {
    plan_selection(s, -1, where);  // first >= 0, step >= 1, last >= first
    const std::string w = where + ": frame selection";
    const std::string range = "(the folder has " + std::to_string(numbers.size()) + " frames, " + numbering + ": " +
                              std::to_string(numbers.front()) + ".." + std::to_string(numbers.back()) + ")";
    if (s.first > numbers.back())
      throw ConfigError(describe(w, "first frame " + std::to_string(s.first) + " is past the end " + range));
    if (s.last && *s.last > numbers.back())
      throw ConfigError(describe(w, "last frame " + std::to_string(*s.last) + " is past the end " + range));
    for (std::size_t k = 0; k < numbers.size(); ++k) {
      const auto n = numbers[k];
      if (n >= s.first && (!s.last || n <= *s.last) && (n - s.first) % s.step == 0) {
        picks_.push_back(k);
        frames_.push_back(n);
      }
    }
    if (picks_.empty()) throw ConfigError(describe(w, "selects no frame " + range));
  }

  std::string channel_;
  bool skip_bad_ = false;
  std::vector<fs::path> files_;
  std::vector<std::size_t> picks_;     // selected files, in order
  std::vector<std::int64_t> frames_;   // their frame numbers
  std::size_t next_ = 0;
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
    if (!is_image_name(it->path())) continue;
    // An image name that is a device, a FIFO or a broken link is a frame that
    // cannot be read: say so rather than drop it.
    if (const auto why = unreadable_reason(it->path()); !why.empty())
      throw InputError(describe(it->path().string(), why));
    if (fs::is_directory(it->path(), ec)) continue;
    if (const auto why = not_regular_reason(it->path()); !why.empty())
      throw InputError(describe(it->path().string(), why));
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
