#include "coexplore/ros/bag_check.h"

#include <bzlib.h>
#include <fmt/format.h>
#include <roslz4/lz4s.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "coexplore/base/parse_util.h"

namespace coexplore::ros1 {
namespace {

namespace fs = std::filesystem;

// The ops of bag format 2.0 (wiki.ros.org/Bags/Format/2.0).
constexpr uint8_t kMsgDef = 0x01, kMsgData = 0x02, kBagHeader = 0x03, kIndexData = 0x04, kChunk = 0x05,
                  kChunkInfo = 0x06, kConnection = 0x07;

struct Corrupt {
  uint64_t at;
  std::string what;
};

uint32_t u32(std::string_view b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

// Bytes [pos, pos + n) of a source: the file or a decompressed chunk.
struct Source {
  virtual ~Source() = default;
  virtual std::string read(uint64_t pos, uint64_t n) = 0;
};

struct FileSource : Source {
  explicit FileSource(const fs::path& p) : in(p, std::ios::binary) {}
  std::string read(uint64_t pos, uint64_t n) override {
    std::string b(n, '\0');
    in.seekg(static_cast<std::streamoff>(pos));
    in.read(b.data(), static_cast<std::streamsize>(n));
    if (!in) throw Corrupt{pos, "the file cannot be read here"};
    return b;
  }
  std::ifstream in;
};

struct MemorySource : Source {
  explicit MemorySource(std::string_view b) : bytes(b) {}
  std::string read(uint64_t pos, uint64_t n) override { return std::string(bytes.substr(pos, n)); }
  std::string_view bytes;
};

// One record: its op, header fields, and where its data lies.
struct Record {
  uint8_t op = 0;
  std::map<std::string, std::string> fields;
  uint64_t data_pos = 0, data_len = 0, next = 0;

  uint64_t field(const char* name, size_t bytes, uint64_t at) const {
    const auto it = fields.find(name);
    if (it == fields.end() || it->second.size() != bytes) {
      throw Corrupt{at, fmt::format("no {}-byte field '{}'", bytes, name)};
    }
    uint64_t v = 0;
    std::memcpy(&v, it->second.data(), bytes);
    return v;
  }
  uint32_t field_u32(const char* name, uint64_t at) const { return static_cast<uint32_t>(field(name, 4, at)); }
};

// The record at `pos`, which with its data must end by `end`.
Record read_record(Source& src, uint64_t pos, uint64_t end) {
  if (end - pos < 8) throw Corrupt{pos, "a record starts with less than 8 bytes left"};
  const uint64_t header_len = u32(src.read(pos, 4), 0);
  if (header_len > end - pos - 8) throw Corrupt{pos, fmt::format("header length {} runs past the end", header_len)};
  const std::string header = src.read(pos + 4, header_len);
  Record r;
  r.data_pos = pos + 8 + header_len;
  r.data_len = u32(src.read(pos + 4 + header_len, 4), 0);
  if (r.data_len > end - r.data_pos) throw Corrupt{pos, fmt::format("data length {} runs past the end", r.data_len)};
  r.next = r.data_pos + r.data_len;
  for (size_t i = 0; i < header.size();) {
    if (header.size() - i < 4) throw Corrupt{pos, "a header field runs past its header"};
    const uint64_t n = u32(header, i);
    if (n > header.size() - i - 4) throw Corrupt{pos, "a header field runs past its header"};
    const std::string_view field(header.data() + i + 4, n);
    const size_t eq = field.find('=');
    if (eq == std::string_view::npos) throw Corrupt{pos, "a header field has no '='"};
    r.fields[std::string(field.substr(0, eq))] = std::string(field.substr(eq + 1));
    i += 4 + n;
  }
  const auto op = r.fields.find("op");
  if (op == r.fields.end() || op->second.size() != 1) throw Corrupt{pos, "a record without its 1-byte op"};
  r.op = static_cast<uint8_t>(op->second[0]);
  return r;
}

// A chunk's records as rosbag will reach them: the offsets from which its
// walk over definition and connection records to the message stays inside.
std::set<uint64_t> safe_starts(std::string_view content, uint64_t chunk_at) {
  MemorySource src(content);
  std::vector<std::pair<uint64_t, uint8_t>> records;
  for (uint64_t pos = 0; pos < content.size();) {
    try {
      const Record r = read_record(src, pos, content.size());
      records.emplace_back(pos, r.op);
      pos = r.next;
    } catch (const Corrupt& c) {
      throw Corrupt{chunk_at, fmt::format("in the chunk, at its byte {}: {}", c.at, c.what)};
    }
  }
  std::set<uint64_t> safe;
  bool next_safe = false;  // rosbag reads past the last record when asked to walk on
  for (auto it = records.rbegin(); it != records.rend(); ++it) {
    next_safe = (it->second != kMsgDef && it->second != kConnection) || next_safe;
    if (next_safe) safe.insert(it->first);
  }
  return safe;
}

// A chunk's records decompressed: rosbag writes chunks of 768 KiB by default;
// a stated size beyond this is a lie or a bomb, refused before allocating it.
constexpr uint32_t kMaxChunkBytes = uint32_t{1} << 30;

// The chunk's records, decompressed to the size its header states.
std::string chunk_content(const Record& r, std::string data, uint64_t at) {
  const auto compression = r.fields.find("compression");
  if (compression == r.fields.end()) throw Corrupt{at, "a chunk without its compression"};
  const uint32_t size = r.field_u32("size", at);
  if (compression->second == "none") {
    if (size != data.size()) throw Corrupt{at, fmt::format("an uncompressed chunk of {} bytes says {}", data.size(), size)};
    return data;
  }
  if (compression->second != "lz4" && compression->second != "bz2") {
    throw Corrupt{at, fmt::format("unknown chunk compression '{}'", io_detail::printable(compression->second))};
  }
  if (size > kMaxChunkBytes) {
    throw Corrupt{at, fmt::format("a {} chunk of {} bytes decompressed, more than {}", compression->second, size,
                                  kMaxChunkBytes)};
  }
  std::string out(size, '\0');
  unsigned int out_size = size;
  const int status =
      compression->second == "lz4"
          ? roslz4_buffToBuffDecompress(data.data(), static_cast<unsigned>(data.size()), out.data(), &out_size)
          : BZ2_bzBuffToBuffDecompress(out.data(), &out_size, data.data(), static_cast<unsigned>(data.size()), 0, 0);
  if (status != 0) throw Corrupt{at, fmt::format("the {} chunk does not decompress", compression->second)};
  if (out_size != size) throw Corrupt{at, fmt::format("the chunk decompresses to {} bytes, not {}", out_size, size)};
  return out;
}

void check_records(Source& file, uint64_t size) {
  std::map<uint64_t, std::set<uint64_t>> chunks;  // file offset -> safe record starts
  const std::set<uint64_t>* last_chunk = nullptr;
  std::vector<std::pair<uint64_t, uint64_t>> chunk_infos;  // record at, chunk_pos
  std::set<uint64_t> starts;
  uint64_t index_pos = 0, header_at = 0;
  for (uint64_t pos = 13; pos < size;) {
    const Record r = read_record(file, pos, size);
    starts.insert(pos);
    if (r.op == kBagHeader) {
      index_pos = r.field("index_pos", 8, pos);
      header_at = pos;
    } else if (r.op == kChunk) {
      last_chunk = &(chunks[pos] = safe_starts(chunk_content(r, file.read(r.data_pos, r.data_len), pos), pos));
    } else if (r.op == kIndexData) {
      const uint32_t count = r.field_u32("count", pos);
      if (r.field_u32("ver", pos) != 1 || r.data_len != uint64_t{count} * 12) {
        throw Corrupt{pos, fmt::format("an index of {} entries holds {} bytes", count, r.data_len)};
      }
      if (!last_chunk) throw Corrupt{pos, "an index before any chunk"};
      const std::string entries = file.read(r.data_pos, r.data_len);
      for (uint32_t k = 0; k < count; ++k) {
        const uint32_t offset = u32(entries, 12 * size_t{k} + 8);
        if (!last_chunk->count(offset)) {
          throw Corrupt{pos, fmt::format("index entry {} names byte {} of its chunk, where no message record starts", k,
                                         offset)};
        }
      }
    } else if (r.op == kChunkInfo) {
      chunk_infos.emplace_back(pos, r.field("chunk_pos", 8, pos));
    } else if (r.op != kConnection && r.op != kMsgData && r.op != kMsgDef) {
      throw Corrupt{pos, fmt::format("unknown record op {}", r.op)};
    }
    pos = r.next;
  }
  // 0: an unindexed bag, which rosbag refuses by itself.
  if (index_pos != 0 && !starts.count(index_pos)) {
    throw Corrupt{header_at, fmt::format("the index position {} starts no record", index_pos)};
  }
  for (const auto& [at, chunk_pos] : chunk_infos) {
    if (!chunks.count(chunk_pos)) throw Corrupt{at, fmt::format("a chunk info points at byte {}, no chunk", chunk_pos)};
  }
}

}  // namespace

void check_bag_structure(const fs::path& path) {
  std::error_code ec;
  const uint64_t size = fs::file_size(path, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot read: {}", path.string(), ec.message()));
  FileSource file(path);
  const std::string magic = size >= 13 ? file.read(0, 13) : std::string();
  if (magic != "#ROSBAG V2.0\n") {
    throw std::runtime_error(fmt::format("{}: not a ROS 1 bag of format 2.0 (it starts '{}')", path.string(),
                                         io_detail::printable(magic.empty() ? file.read(0, size) : magic, 20)));
  }
  try {
    check_records(file, size);
  } catch (const Corrupt& c) {
    throw std::runtime_error(fmt::format("{}: corrupt ROS 1 bag: {} (record at byte {})", path.string(), c.what, c.at));
  } catch (const std::bad_alloc&) {
    throw std::runtime_error(fmt::format("{}: out of memory checking the bag's chunks", path.string()));
  }
}

}  // namespace coexplore::ros1
