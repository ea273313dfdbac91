#include "coexplore/io/sequence.h"

#include <charconv>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <stdexcept>

#include "coexplore/base/atomic_file.h"
#include "coexplore/base/config_file.h"
#include "coexplore/base/parse_util.h"
#include "coexplore/io/depth_png.h"

namespace coexplore {
namespace fs = std::filesystem;

void SequenceCamera::validate() const {
  check_intrinsics(intrinsics);
  check_depth_scale(depth_scale);
}

SequenceCamera read_sequence_camera(const fs::path& file) { return parse_sequence_camera(ConfigFile(file)); }

SequenceCamera parse_sequence_camera(const ConfigFile& file) {
  const ConfigSection s = file.top_level();
  s.check_keys({"width", "height", "fx", "fy", "cx", "cy", "depth_scale"});
  SequenceCamera c;
  c.intrinsics.width = s.required<int>("width");
  c.intrinsics.height = s.required<int>("height");
  c.intrinsics.fx = s.required<double>("fx");
  c.intrinsics.fy = s.required<double>("fy");
  c.intrinsics.cx = s.required<double>("cx");
  c.intrinsics.cy = s.required<double>("cy");
  c.depth_scale = s.required<double>("depth_scale");
  s.checked([&] { c.validate(); });
  return c;
}

std::string sequence_camera_yaml(const SequenceCamera& c) {
  const Intrinsics& k = c.intrinsics;
  return fmt::format(
      "# Intrinsics (pixels) of the depth images; depth_scale in metres per unit.\n"
      "width: {}\nheight: {}\nfx: {}\nfy: {}\ncx: {}\ncy: {}\ndepth_scale: {}\n",
      k.width, k.height, k.fx, k.fy, k.cx, k.cy, c.depth_scale);
}

namespace {

// The lines of a text file, comments ('#' to the end of the line) and blank
// lines dropped, each split into words with its 1-based line number.
struct TextLine {
  int number;
  std::vector<std::string_view> words;
};

std::vector<TextLine> read_lines(std::string_view text) {
  std::vector<TextLine> out;
  size_t pos = 0;
  int number = 0;
  while (const auto line = io_detail::next_line(text, pos)) {
    ++number;
    const std::string_view body = line->substr(0, line->find('#'));
    std::vector<std::string_view> words = io_detail::split_words(body);
    if (!words.empty()) out.push_back({number, std::move(words)});
  }
  return out;
}

// A finite number spelled as the whole token; `what` names it in messages.
double parse_number(std::string_view token, const char* what) {
  double v = 0.0;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, v);
  if (ec == std::errc::result_out_of_range && ptr == end) {
    throw std::invalid_argument(fmt::format("{} '{}' is beyond the range of a double", what, token));
  }
  if (ec != std::errc() || ptr != end) {
    throw std::invalid_argument(fmt::format("{} '{}' is not a number", what, io_detail::printable(token)));
  }
  if (!std::isfinite(v)) throw std::invalid_argument(fmt::format("{} is not finite ({})", what, token));
  return v;
}

[[noreturn]] void fail_at(const fs::path& file, int line, std::string_view problem) {
  throw std::runtime_error(fmt::format("{}:{}: {}", file.string(), line, problem));
}

void check_later(const fs::path& file, int line, double t, double before) {
  if (!(t > before)) {
    fail_at(file, line,
            fmt::format("time stamp {} is not later than the one before ({}): stamps must increase", t, before));
  }
  // Interpolating between the two divides by their difference.
  if (!std::isfinite(t - before)) {
    fail_at(file, line, fmt::format("time stamp {} is too far from the one before ({})", t, before));
  }
}

}  // namespace

std::vector<StampedRow> read_stamped_table(const fs::path& file, std::span<const char* const> fields) {
  return parse_stamped_table(io_detail::read_whole_file(file), file, fields);
}

std::vector<StampedRow> parse_stamped_table(std::string_view text, const fs::path& file,
                                            std::span<const char* const> fields) {
  std::vector<StampedRow> rows;
  for (const TextLine& l : read_lines(text)) {
    if (l.words.size() != fields.size()) {
      fail_at(file, l.number,
              fmt::format("expected {} numbers ({}), got {}", fields.size(), fmt::join(fields, " "), l.words.size()));
    }
    StampedRow r{l.number, std::vector<double>(fields.size())};
    try {
      for (size_t i = 0; i < fields.size(); ++i) r.values[i] = parse_number(l.words[i], fields[i]);
    } catch (const std::invalid_argument& e) {
      fail_at(file, l.number, e.what());
    }
    if (!rows.empty()) check_later(file, l.number, r.values[0], rows.back().values[0]);
    rows.push_back(std::move(r));
  }
  return rows;
}

PoseStream parse_groundtruth(std::string_view text, const fs::path& file) {
  static const char* const kFields[] = {"timestamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
  std::vector<StampedPose> poses;
  for (const StampedRow& r : parse_stamped_table(text, file, kFields)) {
    const std::vector<double>& v = r.values;
    try {
      poses.push_back(make_stamped_pose(v[0], {v[1], v[2], v[3]}, v[4], v[5], v[6], v[7]));
    } catch (const std::invalid_argument& e) {
      fail_at(file, r.line, e.what());
    }
  }
  if (poses.empty()) throw std::runtime_error(fmt::format("{}: holds no pose", file.string()));
  return PoseStream(std::move(poses));
}

std::vector<DepthEntry> parse_depth_list(std::string_view text, const fs::path& file, const fs::path& dir) {
  std::vector<DepthEntry> frames;
  for (const TextLine& l : read_lines(text)) {
    if (l.words.size() != 2) {
      fail_at(file, l.number, fmt::format("expected 'timestamp filename', got {} fields", l.words.size()));
    }
    DepthEntry e;
    e.line = l.number;
    try {
      e.t = parse_number(l.words[0], "timestamp");
    } catch (const std::invalid_argument& err) {
      fail_at(file, l.number, err.what());
    }
    if (!frames.empty()) check_later(file, l.number, e.t, frames.back().t);
    const fs::path name(std::string(l.words[1]));
    // dir / "/x" would drop the sequence folder without a word.
    if (name.is_absolute()) {
      fail_at(file, l.number,
              fmt::format("image '{}' is an absolute path: name it relative to the sequence folder",
                          io_detail::escape_control(name.string())));
    }
    e.file = dir / name;
    if (const std::string problem = io_detail::file_problem(e.file); !problem.empty()) {
      fail_at(file, l.number, fmt::format("image {}: {}", io_detail::escape_control(e.file.string()), problem));
    }
    frames.push_back(std::move(e));
  }
  if (frames.empty()) throw std::runtime_error(fmt::format("{}: lists no depth image", file.string()));
  return frames;
}

Sequence read_sequence(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw std::runtime_error(fmt::format("{}: not a sequence folder (no such directory)", dir.string()));
  }
  Sequence s;
  s.dir = dir;
  s.camera = read_sequence_camera(dir / "camera.yaml");
  s.poses = parse_groundtruth(io_detail::read_whole_file(dir / "groundtruth.txt"), dir / "groundtruth.txt");
  s.frames = parse_depth_list(io_detail::read_whole_file(dir / "depth.txt"), dir / "depth.txt", dir);
  return s;
}

DepthImage Sequence::read_depth(const DepthEntry& frame) const {
  DepthImage image = read_depth_png(frame.file, camera.depth_scale);
  if (image.width != camera.intrinsics.width || image.height != camera.intrinsics.height) {
    throw std::runtime_error(fmt::format("{}: image is {}x{}, {} says {}x{}", frame.file.string(), image.width,
                                         image.height, (dir / "camera.yaml").string(), camera.intrinsics.width,
                                         camera.intrinsics.height));
  }
  return image;
}

uint16_t depth_units(float depth, double depth_scale) {
  if (!(std::isfinite(depth) && depth > 0.0f)) return 0;
  const double units = std::round(static_cast<double>(depth) / depth_scale);
  if (units > 65535.0) {
    throw std::invalid_argument(
        fmt::format("depth {} m is beyond 65535 units of {} m: choose a larger depth_scale", depth, depth_scale));
  }
  return static_cast<uint16_t>(units);
}

SequenceWriter::SequenceWriter(fs::path dir, const SequenceCamera& camera) : dir_(std::move(dir)), camera_(camera) {
  camera_.validate();
  fs::create_directories(dir_ / "depth");
  depth_txt_ = "# timestamp filename\n";
  groundtruth_txt_ = "# timestamp tx ty tz qx qy qz qw (world from camera; camera z forward, x right, y down)\n";
}

StampedPose SequenceWriter::add_pose(double t, const Eigen::Isometry3d& pose) {
  if (!poses_.empty() && !(t > poses_.back().t)) {
    throw std::invalid_argument(fmt::format("pose time stamp {} is not later than the last ({})", t, poses_.back().t));
  }
  const Eigen::Quaterniond q(pose.linear());
  const Eigen::Vector3d p = pose.translation();
  groundtruth_txt_ += fmt::format("{} {} {} {} {} {} {} {}\n", t, p.x(), p.y(),
                                  p.z(), q.x(), q.y(), q.z(), q.w());
  // What a reader makes of the line just written ({} is the shortest text that reads back exactly).
  poses_.push_back(make_stamped_pose(t, p, q.x(), q.y(), q.z(), q.w()));
  return poses_.back();
}

fs::path SequenceWriter::add_depth(double t, const DepthImage& depth) {
  const Intrinsics& k = camera_.intrinsics;
  if (depth.width != k.width || depth.height != k.height ||
      depth.depth.size() != static_cast<size_t>(k.width) * k.height) {
    throw std::invalid_argument(
        fmt::format("depth image is {}x{}, the sequence's camera {}x{}", depth.width, depth.height, k.width, k.height));
  }
  if (frames_ > 0 && !(t > last_depth_t_)) {
    throw std::invalid_argument(fmt::format("depth time stamp {} is not later than the last ({})", t, last_depth_t_));
  }
  std::vector<uint16_t> units(depth.depth.size());
  for (size_t i = 0; i < units.size(); ++i) units[i] = depth_units(depth.depth[i], camera_.depth_scale);
  const std::string name = fmt::format("depth/{:06d}.png", frames_);
  write_depth_png(dir_ / name, k.width, k.height, units);
  depth_txt_ += fmt::format("{} {}\n", t, name);
  ++frames_;
  last_depth_t_ = t;
  return dir_ / name;
}

void SequenceWriter::finish() const {
  write_file_atomic(dir_ / "camera.yaml", sequence_camera_yaml(camera_));
  write_file_atomic(dir_ / "depth.txt", depth_txt_);
  write_file_atomic(dir_ / "groundtruth.txt", groundtruth_txt_);
}

}  // namespace coexplore
