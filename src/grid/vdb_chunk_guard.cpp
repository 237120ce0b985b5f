// A guard in front of OpenVDB 10's chunk decoders.
//
// io::bloscFromStream and io::unzipFromStream read a chunk's int64 length and, when it
// is negative (an uncompressed chunk), copy that many bytes into the caller's buffer
// *before* checking the length against the buffer's size (fixed upstream after 10.0).
// A corrupt file therefore overflows the heap. These definitions interpose on the
// library's (the executable's symbols come first, for the library's own calls too):
// each peeks at the length, refuses a mismatched uncompressed chunk with the error
// OpenVDB would raise, and otherwise hands the untouched stream to the original.
#include <dlfcn.h>

#include <openvdb/io/Compression.h>

#include <istream>
#include <string>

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
    OPENVDB_THROW(openvdb::RuntimeError, "expected a " << expected << "-byte uncompressed chunk, found a "
                                                       << -length << "-byte one (the file is corrupt)");
}

}  // namespace

namespace openvdb {
OPENVDB_USE_VERSION_NAMESPACE
namespace OPENVDB_VERSION_NAME {
namespace io {

void bloscFromStream(std::istream& is, char* data, size_t numBytes) {
  static const Decoder real = original("bloscFromStream");
  if (data) check_uncompressed_length(is, numBytes);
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
