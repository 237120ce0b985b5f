// A guard in front of OpenVDB 10's chunk decoders.
//
// io::bloscFromStream and io::unzipFromStream read a chunk's int64 length and, when it
// is negative (an uncompressed chunk), copy that many bytes into the caller's buffer
// *before* checking the length against the buffer's size (fixed upstream after 10.0).
// A corrupt file therefore overflows the heap. These definitions interpose on the
// library's (the executable's symbols come first, for the library's own calls too):
// each peeks at the length, refuses a mismatched uncompressed chunk with the error
// OpenVDB would raise, and otherwise hands the untouched stream to the original. A
// compressed chunk is first checked by Blosc itself (blosc_cbuffer_validate): libblosc
// 1.21 trusts the sizes in a chunk's header and reads past a damaged one.
#include <blosc.h>
#include <dlfcn.h>

#include <openvdb/io/Compression.h>

#include <istream>
#include <string>
#include <vector>

namespace {

using Decoder = void (*)(std::istream&, char*, size_t);

// The library's own definition, found past ours: the mangled name of
// openvdb::vX_Y::io::<name>(std::istream&, char*, unsigned long).
Decoder original(const char* name) {
  const std::string ns = OPENVDB_PREPROC_STRINGIFY(OPENVDB_VERSION_NAME);
  const std::string mangled = "_ZN7openvdb" + std::to_string(ns.size()) + ns + "2io" +
                              std::to_string(std::string(name).size()) + name + "ERSiPcm";
  void* f = dlsym(RTLD_NEXT, mangled.c_str());
  if (!f) OPENVDB_THROW(openvdb::IoError, "cannot find OpenVDB's " << name);
  return reinterpret_cast<Decoder>(f);
}

void check_uncompressed_length(std::istream& is, size_t expected) {
  openvdb::Int64 length = 0;
  const std::istream::pos_type at = is.tellg();
  is.read(reinterpret_cast<char*>(&length), sizeof length);
  if (!is.good()) OPENVDB_THROW(openvdb::IoError, "the file ends inside a chunk's length (it is truncated)");
  is.seekg(at);
  if (length <= 0 && openvdb::Int64(expected) != -length)
    OPENVDB_THROW(openvdb::RuntimeError, "expected a " << expected << "-byte uncompressed chunk, found a " << -length
                                                       << "-byte one (the file is corrupt)");
}

// A Blosc chunk whose header claims more compressed bytes than the chunk holds makes
// libblosc 1.21 read past its buffer: peek at the chunk and let Blosc validate it first.
void check_blosc_chunk(std::istream& is, size_t expected) {
  openvdb::Int64 length = 0;
  const std::istream::pos_type at = is.tellg();
  is.read(reinterpret_cast<char*>(&length), sizeof length);
  if (!is.good()) OPENVDB_THROW(openvdb::IoError, "the file ends inside a chunk's length (it is truncated)");
  if (length > 0) {
    if (size_t(length) > expected + BLOSC_MAX_OVERHEAD)
      OPENVDB_THROW(openvdb::RuntimeError,
                    "a " << length << "-byte compressed chunk for " << expected << " bytes (the file is corrupt)");
    std::vector<char> chunk(static_cast<size_t>(length));
    is.read(chunk.data(), length);
    if (!is.good()) OPENVDB_THROW(openvdb::IoError, "the file ends inside a compressed chunk (it is truncated)");
    size_t decoded = 0;
    if (blosc_cbuffer_validate(chunk.data(), chunk.size(), &decoded) != 0 || decoded != expected)
      OPENVDB_THROW(openvdb::RuntimeError, "a damaged compressed chunk (the file is corrupt)");
  }
  is.seekg(at);
  if (length <= 0) check_uncompressed_length(is, expected);
}

}  // namespace

namespace openvdb {
OPENVDB_USE_VERSION_NAMESPACE
namespace OPENVDB_VERSION_NAME {
namespace io {

void bloscFromStream(std::istream& is, char* data, size_t numBytes) {
  static const Decoder real = original("bloscFromStream");
  if (data) check_blosc_chunk(is, numBytes);
  real(is, data, numBytes);
}

void unzipFromStream(std::istream& is, char* data, size_t numBytes) {
  static const Decoder real = original("unzipFromStream");
  if (data) check_uncompressed_length(is, numBytes);
  real(is, data, numBytes);
}

}  // namespace io
}  // namespace OPENVDB_VERSION_NAME
}  // namespace openvdb
