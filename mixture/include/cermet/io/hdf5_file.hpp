#pragma once
// The one HDF5 layer of the programs (phase maps, MCA snapshots, FE grids): owned identifiers and
// every library call checked (docs/theory/file-contract.md §3).
//   - A write that fails (a full disk, no permission, a file removed underneath) throws
//     io::OutputError naming the file and the dataset or attribute: the run ends with exit 4 and
//     commits nothing.
//   - A read that fails, or finds a dataset of the wrong rank or more elements than the caller
//     allows, throws io::InputError naming the file and the dataset or attribute (exit 2). The size
//     is taken from the dataspace before anything is allocated, in 64-bit arithmetic.
//   - HDF5's own error-stack printing is off: the message is the one line of the exception.
// hdf5.h stays out of this header, so that the translation units that include it do not see it.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace cermet::io::h5 {

/// The element types the files use (stored in native byte order).
enum class Element { U8, U16, U32, I32, U64, F32, F64 };

template <class T>
constexpr Element element_of();
template <>
constexpr Element element_of<std::uint8_t>() {
  return Element::U8;
}
template <>
constexpr Element element_of<std::uint16_t>() {
  return Element::U16;
}
template <>
constexpr Element element_of<std::uint32_t>() {
  return Element::U32;
}
template <>
constexpr Element element_of<std::int32_t>() {
  return Element::I32;
}
template <>
constexpr Element element_of<std::uint64_t>() {
  return Element::U64;
}
template <>
constexpr Element element_of<float>() {
  return Element::F32;
}
template <>
constexpr Element element_of<double>() {
  return Element::F64;
}

/// An HDF5 identifier closed exactly once, by the close function of its kind. Closing errors in the
/// destructor are ignored (it runs while a failed write unwinds); Writer::close() checks them.
class Id {
 public:
  using Close = int (*)(std::int64_t);
  Id() = default;
  Id(std::int64_t id, Close close) : id_(id), close_(close) {}
  ~Id() { reset(); }
  Id(Id&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Id& operator=(Id&& o) noexcept;
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  std::int64_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  /// Closes now; returns the library's status (negative: failed).
  int reset();

 private:
  std::int64_t id_ = -1;
  Close close_ = nullptr;
};

/// Dataset storage: contiguous, or chunked (at most 256 × 256 elements) and deflated — for maps,
/// which are mostly uniform and compress well.
enum class Storage { Contiguous, ChunkedDeflate };

/// A file being written. The file is complete only after close() returned; a Writer destroyed
/// without close() (an exception unwinding) releases its handles without checking them.
class Writer {
 public:
  /// Creates (truncates) `file`. Throws OutputError if it cannot be created.
  explicit Writer(std::filesystem::path file);
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Creates the group `path` ("/snapshot_0003").
  void create_group(const std::string& path);
  /// Writes `count` elements of `element` at `data` as the dataset `path` of shape `dims` (rank 1
  /// or 2; the product of dims must equal count). Zero-size datasets are allowed.
  void write(const std::string& path, Element element, const void* data, std::uint64_t count,
             const std::vector<std::uint64_t>& dims, Storage storage = Storage::Contiguous);
  template <class T>
  void write(const std::string& path, const std::vector<T>& data,
             const std::vector<std::uint64_t>& dims, Storage storage = Storage::Contiguous) {
    write(path, element_of<T>(), data.data(), data.size(), dims, storage);
  }
  /// Scalar attributes of the object `object` ("/" or a group or dataset path).
  void attribute(const std::string& object, const std::string& name, double value);
  void attribute(const std::string& object, const std::string& name, std::uint64_t value);
  void attribute(const std::string& object, const std::string& name, const std::string& value);
  /// Pushes what is written so far to the file (a killed run keeps the snapshots written so far).
  void flush();
  /// Closes the file, checking that everything reached it. Throws OutputError.
  void close();
  const std::filesystem::path& file() const { return file_; }

 private:
  [[noreturn]] void fail(const std::string& object, const std::string& what) const;
  Id open_object(const std::string& object) const;
  std::filesystem::path file_;
  Id id_;
};

/// A file being read. Errors are io::InputError of the form
/// "FILE: DATASET-OR-ATTRIBUTE: what (accepted: ACCEPTED)".
class Reader {
 public:
  /// Opens `file` read-only; `accepted` says what the file should be ("a phase map written by
  /// cermet-structure"). Throws InputError if it is missing, not a regular file or not HDF5.
  Reader(std::filesystem::path file, std::string accepted);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  bool has_dataset(const std::string& path) const;
  /// The dataset's dimensions (its rank is dims.size()). Throws InputError if it is missing.
  std::vector<std::uint64_t> shape(const std::string& path) const;
  /// Reads the whole dataset converted to T. Throws InputError if it is missing, holds more than
  /// `max_elements` elements (checked before allocating) or cannot be read.
  template <class T>
  std::vector<T> read(const std::string& path, std::uint64_t max_elements) const {
    std::vector<T> data(checked_count(path, max_elements));
    read_into(path, element_of<T>(), data.data());
    return data;
  }

  bool has_attribute(const std::string& name) const;  ///< of the root group
  /// A root attribute holding exactly one number (an array would be written past one value).
  double attribute_double(const std::string& name) const;
  std::uint64_t attribute_u64(const std::string& name) const;
  /// A root string attribute; `max_bytes` bounds it before allocating.
  std::string attribute_string(const std::string& name, std::uint64_t max_bytes) const;

  /// Throws InputError naming this file and `key`.
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  const std::filesystem::path& file() const { return file_; }

 private:
  std::size_t checked_count(const std::string& path, std::uint64_t max_elements) const;
  void read_into(const std::string& path, Element element, void* data) const;
  Id open_number_attribute(const std::string& name) const;
  std::filesystem::path file_;
  std::string accepted_;
  Id id_;
};

/// Switches HDF5's error-stack printing off on the calling thread (every Writer and Reader does it
/// too).
void silence_error_stack();

/// What every program calls first, before any other HDF5 call: the error stack silenced (so that
/// HDF5 calls made by other libraries, deal.II's field output, stay silent too), and no library
/// clean-up at exit. That clean-up flushes files still open, and after a failed write (a full disk)
/// it crashed (SIGSEGV in the metadata cache) after the run had reported its error. Every file
/// that is meant to be complete is closed, checked, before the program ends; one that is still open
/// at exit belongs to a failed run, whose staged outputs are discarded anyway.
void prepare_library_for_program();

/// Product of dims, or UINT64_MAX if it overflows 64 bits.
std::uint64_t element_count(const std::vector<std::uint64_t>& dims);

namespace testing {
/// Makes the n-th checked write call from now on (dataset or attribute write, group creation,
/// flush or close) fail as a full disk would; n <= 0 switches the injection off. The environment
/// variable CERMET_TEST_HDF5_FAIL_AFTER=n does the same for a whole program run (the CLI tests of
/// the write-failure path use it).
void fail_write_after(long n);
}  // namespace testing

}  // namespace cermet::io::h5
