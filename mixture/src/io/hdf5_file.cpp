// The checked HDF5 layer (hdf5_file.hpp). Plain HDF5 C API; the OpenMPI build of the library is
// used serially here.
#include "cermet/io/hdf5_file.hpp"

#include <hdf5.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <system_error>
#include <type_traits>

#include "cermet/io/errors.hpp"
#include "cermet/io/output_file.hpp"

namespace cermet::io::h5 {

static_assert(std::is_same_v<hid_t, std::int64_t>, "Id stores hid_t as std::int64_t");
static_assert(std::is_same_v<herr_t, int>, "Id::Close returns herr_t as int");

namespace {

/// Countdown of the write-failure injection: 0 = off, n > 0 = the n-th checked write fails.
std::atomic<long>& countdown() {
  static std::atomic<long> n = [] {
    const char* env = std::getenv("CERMET_TEST_HDF5_FAIL_AFTER");
    return env ? std::max(0L, std::strtol(env, nullptr, 10)) : 0L;
  }();
  return n;
}

/// True when this checked write call is the one the injection makes fail (errno as a full disk).
bool injected_failure() {
  long n = countdown().load();
  while (n > 0 && !countdown().compare_exchange_weak(n, n - 1)) {
  }
  if (n != 1) return false;
  errno = ENOSPC;
  return true;
}

hid_t native(Element e) {
  switch (e) {
    case Element::U8:
      return H5T_NATIVE_UINT8;
    case Element::U16:
      return H5T_NATIVE_UINT16;
    case Element::U32:
      return H5T_NATIVE_UINT32;
    case Element::I32:
      return H5T_NATIVE_INT32;
    case Element::U64:
      return H5T_NATIVE_UINT64;
    case Element::F32:
      return H5T_NATIVE_FLOAT;
    case Element::F64:
      return H5T_NATIVE_DOUBLE;
  }
  throw std::logic_error("h5: unknown element type");
}

Id close_with(hid_t id, herr_t (*close)(hid_t)) { return Id(id, close); }

}  // namespace

// HDF5 prints its whole error stack on stderr by default (hundreds of lines on a full disk); the
// exception's one line replaces it. The setting is per thread in thread-safe builds, so every
// Writer and Reader sets it on the thread that uses it.
void silence_error_stack() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

void prepare_library_for_program() {
  H5dont_atexit();  // only effective before the library is initialised: hence "first"
  silence_error_stack();
}

Id& Id::operator=(Id&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = -1;
  }
  return *this;
}

int Id::reset() {
  int status = 0;
  if (id_ >= 0 && close_) status = close_(id_);
  id_ = -1;
  return status;
}

std::uint64_t element_count(const std::vector<std::uint64_t>& dims) {
  std::uint64_t n = 1;
  for (const std::uint64_t d : dims) {
    if (d != 0 && n > std::numeric_limits<std::uint64_t>::max() / d)
      return std::numeric_limits<std::uint64_t>::max();
    n *= d;
  }
  return n;
}

namespace testing {
void fail_write_after(long n) { countdown().store(std::max(0L, n)); }
}  // namespace testing

// ---------------------------------------------------------------------------------------------
// Writer

Writer::Writer(std::filesystem::path file) : file_(std::move(file)) {
  silence_error_stack();
  errno = 0;
  if (injected_failure()) fail("", "the file");
  // A strong close degree: closing the file closes every object still open in it, so a failed
  // run leaves no half-open file for the library's exit-time cleanup to flush again.
  Id fapl = close_with(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (!fapl.valid() || H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG) < 0) fail("", "the file");
  id_ = close_with(H5Fcreate(file_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose);
  if (!id_.valid()) fail("", "the file");
}

Writer::~Writer() = default;

void Writer::fail(const std::string& object, const std::string& what) const {
  throw OutputError(output_message(file_, object.empty() ? what : what + " " + object));
}

void Writer::create_group(const std::string& path) {
  errno = 0;
  if (injected_failure()) fail(path, "group");
  Id g = close_with(H5Gcreate2(id_.get(), path.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                    H5Gclose);
  if (!g.valid() || g.reset() < 0) fail(path, "group");
}

void Writer::write(const std::string& path, Element element, const void* data, std::uint64_t count,
                   const std::vector<std::uint64_t>& dims, Storage storage) {
  if (dims.empty() || dims.size() > 2 || element_count(dims) != count)
    throw std::logic_error("h5: dataset " + path + " has a shape that does not match its data");
  errno = 0;
  if (injected_failure()) fail(path, "dataset");
  const int rank = int(dims.size());
  hsize_t d[2] = {0, 0};
  for (int k = 0; k < rank; ++k) d[k] = hsize_t(dims[std::size_t(k)]);
  Id space = close_with(H5Screate_simple(rank, d, nullptr), H5Sclose);
  Id plist = close_with(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (!space.valid() || !plist.valid()) fail(path, "dataset");
  // An empty dataset cannot be chunked (chunk sizes must be positive); it stays contiguous.
  if (storage == Storage::ChunkedDeflate && count > 0) {
    hsize_t chunk[2];
    for (int k = 0; k < rank; ++k) chunk[k] = std::min<hsize_t>(d[k], 256);
    if (H5Pset_chunk(plist.get(), rank, chunk) < 0 || H5Pset_deflate(plist.get(), 4) < 0)
      fail(path, "dataset");
  }
  Id set = close_with(H5Dcreate2(id_.get(), path.c_str(), native(element), space.get(), H5P_DEFAULT,
                                 plist.get(), H5P_DEFAULT),
                      H5Dclose);
  if (!set.valid()) fail(path, "dataset");
  if (count > 0 && H5Dwrite(set.get(), native(element), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail(path, "dataset");
  if (set.reset() < 0) fail(path, "dataset");
}

Id Writer::open_object(const std::string& object) const {
  Id o = close_with(H5Oopen(id_.get(), object.c_str(), H5P_DEFAULT), H5Oclose);
  if (!o.valid()) fail(object, "object");
  return o;
}

namespace {
/// One scalar attribute of `type` written from `value`; false if any call failed.
bool write_scalar_attribute(hid_t object, const std::string& name, hid_t type, const void* value) {
  Id space = close_with(H5Screate(H5S_SCALAR), H5Sclose);
  if (!space.valid()) return false;
  Id attr = close_with(
      H5Acreate2(object, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  return attr.valid() && H5Awrite(attr.get(), type, value) >= 0 && attr.reset() >= 0;
}
}  // namespace

void Writer::attribute(const std::string& object, const std::string& name, double value) {
  errno = 0;
  if (injected_failure()) fail(object + "@" + name, "attribute");
  Id o = open_object(object);
  if (!write_scalar_attribute(o.get(), name, H5T_NATIVE_DOUBLE, &value))
    fail(object + "@" + name, "attribute");
}

void Writer::attribute(const std::string& object, const std::string& name, std::uint64_t value) {
  errno = 0;
  if (injected_failure()) fail(object + "@" + name, "attribute");
  Id o = open_object(object);
  if (!write_scalar_attribute(o.get(), name, H5T_NATIVE_UINT64, &value))
    fail(object + "@" + name, "attribute");
}

void Writer::attribute(const std::string& object, const std::string& name,
                       const std::string& value) {
  errno = 0;
  if (injected_failure()) fail(object + "@" + name, "attribute");
  Id o = open_object(object);
  Id type = close_with(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!type.valid() || H5Tset_size(type.get(), value.size() + 1) < 0 ||
      !write_scalar_attribute(o.get(), name, type.get(), value.c_str()))
    fail(object + "@" + name, "attribute");
}

void Writer::flush() {
  errno = 0;
  if (injected_failure() || H5Fflush(id_.get(), H5F_SCOPE_LOCAL) < 0) fail("", "the file");
}

void Writer::close() {
  errno = 0;
  if (injected_failure()) fail("", "the file");
  if (id_.reset() < 0) fail("", "the file");
}

// ---------------------------------------------------------------------------------------------
// Reader

Reader::Reader(std::filesystem::path file, std::string accepted)
    : file_(std::move(file)), accepted_(std::move(accepted)) {
  silence_error_stack();
  std::error_code ec;
  const auto st = std::filesystem::status(file_, ec);
  if (ec || !std::filesystem::exists(st)) fail("", "file not found");
  if (!std::filesystem::is_regular_file(st))
    fail("", "is not a regular file (a directory, device or pipe)");
  if (H5Fis_hdf5(file_.c_str()) <= 0) fail("", "not an HDF5 file");
  id_ = close_with(H5Fopen(file_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!id_.valid()) fail("", "cannot open");
}

Reader::~Reader() = default;

void Reader::fail(const std::string& key, const std::string& what) const {
  throw InputError(input_message(file_.string(), key, what, accepted_));
}

bool Reader::has_dataset(const std::string& path) const {
  return H5Lexists(id_.get(), path.c_str(), H5P_DEFAULT) > 0;
}

std::vector<std::uint64_t> Reader::shape(const std::string& path) const {
  if (!has_dataset(path)) fail(path, "dataset missing");
  Id set = close_with(H5Dopen2(id_.get(), path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!set.valid()) fail(path, "is not a dataset");
  Id space = close_with(H5Dget_space(set.get()), H5Sclose);
  const int rank = space.valid() ? H5Sget_simple_extent_ndims(space.get()) : -1;
  if (rank < 0) fail(path, "dataset cannot be read");
  std::vector<hsize_t> d(std::size_t(rank), 0);
  if (rank > 0 && H5Sget_simple_extent_dims(space.get(), d.data(), nullptr) < 0)
    fail(path, "dataset cannot be read");
  return {d.begin(), d.end()};
}

std::size_t Reader::checked_count(const std::string& path, std::uint64_t max_elements) const {
  const std::uint64_t n = element_count(shape(path));
  if (n > max_elements)
    fail(path, "dataset has " +
                   (n == std::numeric_limits<std::uint64_t>::max() ? std::string("over 1.8e19")
                                                                   : std::to_string(n)) +
                   " elements, more than the limit of " + std::to_string(max_elements));
  return std::size_t(n);
}

void Reader::read_into(const std::string& path, Element element, void* data) const {
  Id set = close_with(H5Dopen2(id_.get(), path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!set.valid()) fail(path, "is not a dataset");
  if (element_count(shape(path)) == 0) return;
  if (H5Dread(set.get(), native(element), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail(path, "dataset cannot be read (wrong type or damaged file)");
}

bool Reader::has_attribute(const std::string& name) const {
  return H5Aexists_by_name(id_.get(), "/", name.c_str(), H5P_DEFAULT) > 0;
}

Id Reader::open_number_attribute(const std::string& name) const {
  if (!has_attribute(name)) fail(name, "attribute missing");
  Id attr =
      close_with(H5Aopen_by_name(id_.get(), "/", name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.valid()) fail(name, "attribute cannot be read");
  Id space = close_with(H5Aget_space(attr.get()), H5Sclose);
  Id type = close_with(H5Aget_type(attr.get()), H5Tclose);
  const H5T_class_t cls = type.valid() ? H5Tget_class(type.get()) : H5T_NO_CLASS;
  if (!space.valid() || H5Sget_simple_extent_npoints(space.get()) != 1 ||
      (cls != H5T_FLOAT && cls != H5T_INTEGER))
    fail(name, "attribute is not a single number");
  return attr;
}

double Reader::attribute_double(const std::string& name) const {
  const Id attr = open_number_attribute(name);
  double v = 0;
  if (H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &v) < 0) fail(name, "attribute cannot be read");
  return v;
}

std::uint64_t Reader::attribute_u64(const std::string& name) const {
  const Id attr = open_number_attribute(name);
  std::uint64_t v = 0;
  if (H5Aread(attr.get(), H5T_NATIVE_UINT64, &v) < 0) fail(name, "attribute cannot be read");
  return v;
}

std::string Reader::attribute_string(const std::string& name, std::uint64_t max_bytes) const {
  if (!has_attribute(name)) fail(name, "attribute missing");
  Id attr =
      close_with(H5Aopen_by_name(id_.get(), "/", name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.valid()) fail(name, "attribute cannot be read");
  Id space = close_with(H5Aget_space(attr.get()), H5Sclose);
  Id type = close_with(H5Aget_type(attr.get()), H5Tclose);
  if (!space.valid() || !type.valid() || H5Sget_simple_extent_npoints(space.get()) != 1 ||
      H5Tget_class(type.get()) != H5T_STRING)
    fail(name, "attribute is not a single string");
  if (H5Tis_variable_str(type.get()) > 0)
    fail(name, "attribute is a variable-length string (a fixed-length one is expected)");
  const std::size_t n = H5Tget_size(type.get());
  if (n == 0 || n > max_bytes)
    fail(name, "attribute has " + std::to_string(n) + " bytes, more than the limit of " +
                   std::to_string(max_bytes));
  std::string s(n, '\0');
  Id mem = close_with(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!mem.valid() || H5Tset_size(mem.get(), n) < 0 || H5Aread(attr.get(), mem.get(), s.data()) < 0)
    fail(name, "attribute cannot be read");
  s.resize(s.find('\0') == std::string::npos ? n : s.find('\0'));
  return s;
}

}  // namespace cermet::io::h5
