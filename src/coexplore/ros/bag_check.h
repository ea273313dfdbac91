#pragma once
// The structure of a ROS 1 bag (format 2.0), checked before rosbag reads it.
// rosbag trusts the lengths and offsets inside a chunk: an index entry that
// names a byte beyond its chunk, or a record length that runs past it, makes
// rosbag read outside its buffer (a SIGSEGV). The check walks the file
// record by record, decompresses each chunk as rosbag would, and refuses any
// such lie; rosbag then reads only what was checked.

#include <filesystem>

namespace coexplore::ros1 {

/// Throws std::runtime_error "FILE: corrupt ROS 1 bag: PROBLEM (record at byte
/// N)" unless: the file starts "#ROSBAG V2.0"; every record (and every header
/// field) lies within the file; every chunk is uncompressed, lz4 or bz2 and
/// decompresses to its stated size, tiled by records; every index entry names
/// a record of its chunk from which rosbag's walk to the message record stays
/// inside the chunk; every chunk-info record points at a chunk.
void check_bag_structure(const std::filesystem::path& bag);

}  // namespace coexplore::ros1
