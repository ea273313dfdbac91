#include "coexplore/io/map_writers.h"

#include <fmt/format.h>
#include <ostream>
#include <stdexcept>

#include "coexplore/base/atomic_file.h"

namespace coexplore {

std::unique_ptr<octomap::OcTree> to_octree(const OccupancyGrid& grid) {
  const GridGeometry& g = grid.geometry();
  auto tree = std::make_unique<octomap::OcTree>(g.resolution());
  // Our clamping is per sensor; widen the tree's so that it keeps our values.
  float lo = 0.0f, hi = 0.0f;
  for (int64_t i = 0; i < grid.num_cells(); ++i) {
    if (!grid.observed(i)) continue;
    lo = std::min(lo, grid.log_odds(i));
    hi = std::max(hi, grid.log_odds(i));
  }
  tree->setClampingThresMin(std::min(0.1192, probability_from_log_odds(lo)));
  tree->setClampingThresMax(std::max(0.971, probability_from_log_odds(hi)));
  tree->setOccupancyThres(0.5);  // ours: occupied when log-odds >= 0
  for (int64_t i = 0; i < grid.num_cells(); ++i) {
    if (!grid.observed(i)) continue;
    const Eigen::Vector3d c = g.center(i);
    octomap::OcTreeKey key;
    if (!tree->coordToKeyChecked(octomap::point3d(float(c.x()), float(c.y()), float(c.z())), key)) {
      throw std::invalid_argument(fmt::format("cell centre ({}, {}, {}) is outside OctoMap's range at resolution {}",
                                              c.x(), c.y(), c.z(), g.resolution()));
    }
    tree->setNodeValue(key, grid.log_odds(i), /*lazy_eval=*/true);
  }
  tree->updateInnerOccupancy();
  tree->prune();
  return tree;
}

namespace {
// OctoMap keeps the .bt magic line protected; a derived name reaches it.
struct BinaryHeader : octomap::AbstractOccupancyOcTree {
  using octomap::AbstractOccupancyOcTree::binaryFileHeader;
};
}  // namespace

void write_octomap_bt(std::ostream& out, const OccupancyGrid& grid) {
  auto tree = to_octree(grid);
  // What OcTree::writeBinary does, minus its " done." on stderr: maximum
  // likelihood values, prune, the header lines readBinary expects, the data.
  tree->toMaxLikelihood();
  tree->prune();
  out << BinaryHeader::binaryFileHeader << "\n# written by coexplore: the shared map, observed cells only\n"
      << "id " << tree->getTreeType() << "\nsize " << tree->size() << "\nres " << tree->getResolution()
      << "\ndata\n";
  // A direct call, not a virtual one: the header's instantiation, built with
  // OCTOMAP_NODEBUGOUT, and never liboctomap's own, which prints "Writing N
  // nodes" on stderr (the one-line error contract) unless the optimiser
  // happened to devirtualise the call.
  tree->octomap::OcTree::writeBinaryData(out);
  if (!out) throw std::runtime_error("OctoMap failed to write the binary tree");
}

void write_octomap_bt(const std::filesystem::path& path, const OccupancyGrid& grid) {
  write_file_atomic(path, [&](std::ostream& out) { write_octomap_bt(out, grid); });
}

void write_cells_ply(std::ostream& out, const OccupancyGrid& grid, PlyFormat format) {
  const GridGeometry& g = grid.geometry();
  std::vector<int64_t> cells;
  for (int64_t i = 0; i < grid.num_cells(); ++i) {
    if (grid.roi(i) || grid.state(i) == CellState::kOccupied) cells.push_back(i);
  }
  out << "ply\nformat " << (format == PlyFormat::kAscii ? "ascii" : "binary_little_endian")
      << " 1.0\ncomment coexplore map cells: red occupied, green ROI, yellow occupied in the ROI\n"
      << "comment resolution " << g.resolution() << "\nelement vertex " << cells.size()
      << "\nproperty float x\nproperty float y\nproperty float z\n"
         "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  for (int64_t i : cells) {
    const Eigen::Vector3f c = g.center(i).cast<float>();
    const bool occ = grid.state(i) == CellState::kOccupied;
    const unsigned char* rgb = !grid.roi(i) ? kOccupiedRgb : occ ? kRoiOccupiedRgb : kRoiRgb;
    if (format == PlyFormat::kAscii) {
      out << fmt::format("{} {} {} {} {} {}\n", c.x(), c.y(), c.z(), rgb[0], rgb[1], rgb[2]);
    } else {
      out.write(reinterpret_cast<const char*>(c.data()), 3 * sizeof(float));
      out.write(reinterpret_cast<const char*>(rgb), 3);
    }
  }
}

void write_cells_ply(const std::filesystem::path& path, const OccupancyGrid& grid, PlyFormat format) {
  write_file_atomic(path, [&](std::ostream& out) { write_cells_ply(out, grid, format); });
}

nlohmann::json map_stats_json(const OccupancyGrid& grid) {
  const GridGeometry& g = grid.geometry();
  const MapCounts counts = grid.counts();
  int64_t roi_state[3] = {0, 0, 0};
  for (int64_t i = 0; i < grid.num_cells(); ++i) {
    if (grid.roi(i)) ++roi_state[static_cast<int>(grid.state(i))];
  }
  const Eigen::Vector3d mx = g.max();
  nlohmann::json j;
  j["unknown"] = counts.unknown;
  j["free"] = counts.free;
  j["occupied"] = counts.occupied;
  j["roi"] = counts.roi;
  j["roi_unknown"] = roi_state[static_cast<int>(CellState::kUnknown)];
  j["roi_free"] = roi_state[static_cast<int>(CellState::kFree)];
  j["roi_occupied"] = roi_state[static_cast<int>(CellState::kOccupied)];
  j["map_entropy_bits"] = grid.map_entropy_bits();
  j["roi_entropy_bits"] = grid.roi_entropy_bits();
  j["grid"] = {{"min", {g.min().x(), g.min().y(), g.min().z()}},
               {"max", {mx.x(), mx.y(), mx.z()}},
               {"resolution", g.resolution()},
               {"dims", {g.dims().x(), g.dims().y(), g.dims().z()}},
               {"num_cells", g.num_cells()},
               {"planar", g.is_planar()}};
  return j;
}

nlohmann::json scan_report_json(const ScanReport& r) {
  return {{"rays", r.rays},           {"hits", r.hits},
          {"no_return", r.no_return}, {"skipped_nonfinite", r.skipped_nonfinite},
          {"cells_hit", r.cells_hit}, {"cells_missed", r.cells_missed}};
}

void write_json(std::ostream& out, const nlohmann::json& j) { out << j.dump(2) << "\n"; }

void write_json(const std::filesystem::path& path, const nlohmann::json& j) {
  write_file_atomic(path, [&](std::ostream& out) { write_json(out, j); });
}

void stage_map_outputs(AtomicFileSet& files, const OccupancyGrid& grid, const nlohmann::json& stats,
                       const std::filesystem::path& out_dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(out_dir, ec) && !fs::is_directory(out_dir, ec)) {
    throw std::runtime_error(fmt::format("{}: exists and is not a directory", out_dir.string()));
  }
  fs::create_directories(out_dir, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot create {}: {}", out_dir.string(), ec.message()));
  files.stage(out_dir / "map.bt", [&](std::ostream& out) { write_octomap_bt(out, grid); });
  files.stage(out_dir / "cells.ply", [&](std::ostream& out) { write_cells_ply(out, grid, PlyFormat::kBinaryLittleEndian); });
  files.stage(out_dir / "stats.json", [&](std::ostream& out) { write_json(out, stats); });
}

void write_map_outputs(const OccupancyGrid& grid, const nlohmann::json& stats, const std::filesystem::path& out_dir) {
  AtomicFileSet files;
  stage_map_outputs(files, grid, stats, out_dir);
  files.commit();
}

}  // namespace coexplore
