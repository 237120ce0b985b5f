// The .vdb layout as OpenVDB writes it (io/Archive, io/GridDescriptor, MetaMap):
//   header: int64 magic, uint32 file version, uint32 x2 library version,
//           char has-grid-offsets, [char compressed, versions 220-221], 36-byte UUID
//   file metadata: uint32 count, then count x (string name, string type, uint32 size, bytes)
//   int32 grid count, then per grid a descriptor: string name, string type,
//           string instance parent, int64 grid, block and end offsets (the .vdb format's words), and at the grid
//           offset (right after the descriptor) the grid: [uint32 compression, version
//           >= 222], metadata as above, the transform (a string naming the map, then
//           the map), the tree. The next descriptor starts at the end offset.
// Strings are a uint32 length and that many bytes. Grids follow their descriptors, so
// the file reads front to back, which is how io::Stream reads it.
#include "grid/vdb_check.h"

#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <vector>

#include "util/error.h"
#include "util/memory_limit.h"

namespace felt {

namespace {

constexpr int64_t kMagic = 0x56444220;
constexpr uint32_t kOldestVersion = 221, kNewestVersion = 224;
// Names (grids, types, metadata keys) are short; metadata values may be long.
constexpr uint32_t kLongestName = 1 << 16;

struct Corrupt {
  std::string why;
};

class Reader {
 public:
  explicit Reader(const std::string& bytes) : bytes_(bytes) {}
  int64_t at() const { return pos_; }
  int64_t size() const { return int64_t(bytes_.size()); }
  int64_t left() const { return size() - pos_; }
  void seek(int64_t pos) { pos_ = pos; }
  template <class T>
  T value(const char* what) {
    T v;
    if (int64_t(sizeof v) > left()) throw Corrupt{std::string("it ends inside ") + what + " (it is truncated)"};
    std::memcpy(&v, bytes_.data() + pos_, sizeof v);
    pos_ += int64_t(sizeof v);
    return v;
  }
  std::string string(const char* what, uint32_t most) {
    const uint32_t n = value<uint32_t>(what);
    if (int64_t(n) > left())
      throw Corrupt{std::string(what) + " claims " + std::to_string(n) +
                    " bytes, more than the file has left (it is truncated or corrupt)"};
    if (n > most)
      throw Corrupt{std::string(what) + " claims " + std::to_string(n) +
                    " bytes, more than any name takes (it is corrupt)"};
    std::string s = bytes_.substr(size_t(pos_), n);
    pos_ += n;
    return s;
  }
  void skip(int64_t n, const char* what) {
    if (n < 0 || n > left())
      throw Corrupt{std::string(what) + " runs past the end of the file (it is truncated or corrupt)"};
    pos_ += n;
  }

 private:
  const std::string& bytes_;
  int64_t pos_ = 0;
};

// What the copy changes: byte ranges left out, and metadata counts rewritten.
struct Edits {
  std::vector<std::pair<int64_t, int64_t>> dropped;  // [from, to)
  std::vector<std::pair<int64_t, uint32_t>> counts;  // offset of a count, new value
};

void check_metadata(Reader& r, Edits* edits) {
  const int64_t count_at = r.at();
  const uint32_t count = r.value<uint32_t>("the metadata count");
  // Each entry takes at least three 4-byte lengths.
  if (int64_t(count) * 12 > r.left())
    throw Corrupt{"it claims " + std::to_string(count) +
                  " metadata entries, more than the file can hold (it is truncated or corrupt)"};
  uint32_t kept = count;
  for (uint32_t i = 0; i < count; ++i) {
    const int64_t entry = r.at();
    r.string("a metadata name", kLongestName);
    const std::string type = r.string("a metadata type", kLongestName);
    r.skip(r.value<uint32_t>("a metadata size"), "a metadata value");
    if (edits && type == "__delayedload") {
      edits->dropped.emplace_back(entry, r.at());
      --kept;
    }
  }
  if (edits && kept != count) edits->counts.emplace_back(count_at, kept);
}

bool printable(const std::string& s) {
  for (const char c : s)
    if (!std::isprint(static_cast<unsigned char>(c))) return false;
  return !s.empty();
}

void check(Reader& r, Edits& edits) {
  if (r.left() < 8 + 4 + 8 + 1 + 36) throw Corrupt{"it is too short to be a VDB file"};
  if (r.value<int64_t>("the magic number") != kMagic) throw Corrupt{"it is not a VDB file (no VDB magic number)"};
  const uint32_t version = r.value<uint32_t>("the version");
  if (version < kOldestVersion || version > kNewestVersion)
    throw Corrupt{"its format version " + std::to_string(version) + " is not one FELT reads (" +
                  std::to_string(kOldestVersion) + " to " + std::to_string(kNewestVersion) + ")"};
  r.skip(8, "the library version");
  if (r.value<char>("the grid-offsets flag") == 0)
    throw Corrupt{"it is a VDB stream without grid offsets; FELT reads VDB files"};
  if (version < 222) r.skip(1, "the compression flag");
  r.skip(36, "the UUID");
  check_metadata(r, nullptr);
  const int32_t grids = r.value<int32_t>("the grid count");
  // A descriptor takes at least three 4-byte lengths and three 8-byte offsets.
  if (grids < 0 || int64_t(grids) * 36 > r.left())
    throw Corrupt{"it claims " + std::to_string(grids) +
                  " grids, more than the file can hold (it is truncated or corrupt)"};
  for (int32_t g = 0; g < grids; ++g) {
    const std::string name = r.string("a grid name", kLongestName);
    const std::string type = r.string("a grid type", kLongestName);
    const std::string parent = r.string("a grid's instance parent", kLongestName);
    const int64_t grid = r.value<int64_t>("a grid offset"), block = r.value<int64_t>("a grid offset"),
                  end = r.value<int64_t>("a grid offset");
    const std::string which = "grid " + std::to_string(g) + (printable(name) ? " ('" + name + "')" : "");
    if (!printable(type)) throw Corrupt{which + " has no readable type name (it is corrupt)"};
    if (end > r.size())
      throw Corrupt{which + " ends at byte " + std::to_string(end) + ", past the file's " + std::to_string(r.size()) +
                    " bytes (it is truncated)"};
    const bool instance = !parent.empty();
    if (grid != r.at() || end < grid || (!instance && (block < grid || block > end)))
      throw Corrupt{which + " has offsets out of order (" + std::to_string(grid) + ", " + std::to_string(block) + ", " +
                    std::to_string(end) + "; it is corrupt)"};
    if (version >= 222) r.skip(4, "a grid's compression flags");
    check_metadata(r, &edits);
    const std::string map = r.string("a grid's transform", 256);
    if (!printable(map)) throw Corrupt{which + " has a transform with no readable map type (it is corrupt)"};
    if (r.at() > (instance ? end : block)) throw Corrupt{which + "'s metadata runs past its own data (it is corrupt)"};
    r.seek(end);
  }
}

}  // namespace

std::string checked_vdb_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw Error("cannot read '" + path + "': " + std::strerror(errno));
  const std::streamoff size = in.tellg();
  check_allocation(double(size), "reading '" + path + "'");
  std::string bytes(size_t(size), '\0');
  in.seekg(0);
  if (!in.read(bytes.data(), size)) throw Error("cannot read '" + path + "': the read failed");
  Reader r(bytes);
  Edits edits;
  try {
    check(r, edits);
  } catch (const Corrupt& c) { throw Error("cannot read '" + path + "': " + c.why); }
  if (edits.dropped.empty()) return bytes;
  for (const auto& [at, count] : edits.counts) std::memcpy(bytes.data() + at, &count, sizeof count);
  std::string out;
  out.reserve(bytes.size());
  int64_t from = 0;
  for (const auto& [begin, end] : edits.dropped) {
    out.append(bytes, size_t(from), size_t(begin - from));
    from = end;
  }
  out.append(bytes, size_t(from), std::string::npos);
  return out;
}

}  // namespace felt
