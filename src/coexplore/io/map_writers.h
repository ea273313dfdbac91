#pragma once
// Writing the shared map: an OctoMap .bt, a PLY of occupied and ROI cells, and
// statistics as JSON, alone or as one set of outputs.

#include <filesystem>
#include <iosfwd>
#include <memory>
#include <nlohmann/json.hpp>
#include <octomap/OcTree.h>

#include "coexplore/base/atomic_file.h"
#include "coexplore/io/point_cloud.h"
#include "coexplore/map/occupancy_grid.h"
#include "coexplore/map/scan_integrator.h"

namespace coexplore {

/// An OcTree at the grid's resolution holding every observed cell's log-odds at
/// its centre (unknown cells stay absent), pruned. The cells map one to one onto
/// OctoMap voxels when the grid's min corner is a multiple of the resolution
/// (otherwise each cell goes to the voxel holding its centre). Throws
/// std::invalid_argument if the grid exceeds OctoMap's key range.
std::unique_ptr<octomap::OcTree> to_octree(const OccupancyGrid& grid);

/// Writes the map as an OctoMap binary tree (.bt). Like every .bt, it stores only
/// observed cells and only their binary state (occupied / free).
void write_octomap_bt(std::ostream& out, const OccupancyGrid& grid);
void write_octomap_bt(const std::filesystem::path& path, const OccupancyGrid& grid);

/// Colours of the cells PLY.
inline constexpr unsigned char kOccupiedRgb[3] = {220, 40, 40};    ///< occupied, outside the ROI
inline constexpr unsigned char kRoiRgb[3] = {40, 200, 70};         ///< ROI, not occupied
inline constexpr unsigned char kRoiOccupiedRgb[3] = {240, 200, 30};  ///< occupied inside the ROI

/// Writes one vertex per occupied or ROI cell, at the cell centre, with float
/// x, y, z and uchar red, green, blue (the colours above).
void write_cells_ply(std::ostream& out, const OccupancyGrid& grid, PlyFormat format);
void write_cells_ply(const std::filesystem::path& path, const OccupancyGrid& grid, PlyFormat format);

/// unknown, free, occupied, roi (cell counts), roi_unknown/roi_free/roi_occupied,
/// map_entropy_bits, roi_entropy_bits and grid {min, max, resolution, dims,
/// num_cells, planar}.
nlohmann::json map_stats_json(const OccupancyGrid& grid);
/// The counters of one scan integration.
nlohmann::json scan_report_json(const ScanReport& report);

/// Writes JSON (indented, trailing newline) atomically.
void write_json(std::ostream& out, const nlohmann::json& j);
void write_json(const std::filesystem::path& path, const nlohmann::json& j);

/// Writes out_dir/map.bt, cells.ply (binary) and stats.json (`stats`), creating
/// out_dir if needed; all three are staged as temporaries and renamed only
/// when all succeeded. Throws std::runtime_error naming the path otherwise.
void write_map_outputs(const OccupancyGrid& grid, const nlohmann::json& stats, const std::filesystem::path& out_dir);
/// The same three files staged in `files` (out_dir created), for a caller
/// whose other outputs must appear together with them; files.commit() renames.
void stage_map_outputs(AtomicFileSet& files, const OccupancyGrid& grid, const nlohmann::json& stats,
                       const std::filesystem::path& out_dir);

}  // namespace coexplore
