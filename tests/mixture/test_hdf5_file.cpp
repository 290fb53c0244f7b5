// The checked HDF5 layer (cermet/io/hdf5_file.hpp): a round trip is exact; a failed write is one
// io::OutputError and HDF5 prints nothing; oversized or malformed datasets and attributes are
// io::InputErrors found from the dataspace before anything is allocated.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <hdf5.h>

#include "cermet/io/errors.hpp"
#include "cermet/io/hdf5_file.hpp"
#include "cermet/mixture/phase_map_io.hpp"

namespace fs = std::filesystem;
namespace h5 = cermet::io::h5;
using cermet::io::InputError;
using cermet::io::OutputError;

namespace {

fs::path scratch_file(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "cermet_hdf5_file_test";
  fs::create_directories(dir);
  const fs::path f = dir / name;
  fs::remove(f);
  return f;
}

template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

/// A file with one uint8 dataset `name` of shape dims, chunked and never written: its dataspace
/// says dims but the file stays a few kB (what a forged map looks like).
void forged_dataset(const fs::path& f, const char* name, std::vector<hsize_t> dims) {
  const hid_t file = H5Fcreate(f.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t space = H5Screate_simple(int(dims.size()), dims.data(), nullptr);
  const hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
  std::vector<hsize_t> chunk(dims.size(), 1);
  chunk.back() = std::min<hsize_t>(dims.back(), 1024);
  H5Pset_chunk(plist, int(chunk.size()), chunk.data());
  const hid_t set =
      H5Dcreate2(file, name, H5T_NATIVE_UINT8, space, H5P_DEFAULT, plist, H5P_DEFAULT);
  H5Dclose(set);
  H5Pclose(plist);
  H5Sclose(space);
  H5Fclose(file);
}

}  // namespace

TEST(Hdf5File, RoundTripOfDatasetsAndAttributesIsExact) {
  const fs::path f = scratch_file("roundtrip.h5");
  const std::vector<double> d = {1.5, -2.25, 3e-300, std::numeric_limits<double>::max(), 0, 7};
  const std::vector<std::int32_t> ids = {-1, 0, 2147483647, -2147483647 - 1};
  {
    h5::Writer w(f);
    w.create_group("g");
    w.write("g/values", d, {2, 3}, h5::Storage::ChunkedDeflate);
    w.write("ids", ids, {4});
    w.write("empty", std::vector<float>{}, {0, 3});
    w.attribute("/", "pixel_size_m", 1e-7);
    w.attribute("/", "seed", std::uint64_t(0xFEDCBA9876543210ULL));
    w.attribute("/", "note", std::string("bottom_to_top"));
    w.close();
  }
  const h5::Reader r(f, "a test file");
  EXPECT_EQ(r.shape("g/values"), (std::vector<std::uint64_t>{2, 3}));
  EXPECT_EQ(r.read<double>("g/values", 6), d);
  EXPECT_EQ(r.read<std::int32_t>("ids", 4), ids);
  EXPECT_TRUE(r.read<float>("empty", 0).empty());
  EXPECT_EQ(r.attribute_double("pixel_size_m"), 1e-7);
  EXPECT_EQ(r.attribute_u64("seed"), 0xFEDCBA9876543210ULL);
  EXPECT_EQ(r.attribute_string("note", 100), "bottom_to_top");
}

TEST(Hdf5File, EveryInjectedWriteFailureIsOneOutputErrorAndHdf5StaysSilent) {
  // Each checked call of a small file in turn fails as a full disk would: creation, group,
  // dataset, attribute, flush, close (6 calls). Each must surface as OutputError naming the file,
  // with nothing from HDF5's error stack on stderr, and leave the library usable.
  const fs::path f = scratch_file("inject.h5");
  const auto write_all = [&] {
    h5::Writer w(f);
    w.create_group("g");
    w.write("g/x", std::vector<double>{1, 2, 3}, {3});
    w.attribute("g", "time_s", 1.0);
    w.flush();
    w.close();
  };
  for (long n = 1; n <= 6; ++n) {
    h5::testing::fail_write_after(n);
    ::testing::internal::CaptureStderr();
    const std::string msg = message_of([&] {
      try {
        write_all();
      } catch (const OutputError&) {
        throw;
      } catch (const std::exception& e) {
        throw std::runtime_error(std::string("not an OutputError: ") + e.what());
      }
    });
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_NE(msg.find(f.string() + ": cannot write"), std::string::npos) << n << ": " << msg;
    EXPECT_NE(msg.find("No space left on device"), std::string::npos) << n << ": " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << n;
    EXPECT_EQ(err, "") << n;
  }
  h5::testing::fail_write_after(0);
  write_all();  // the library is not left in a broken state
  EXPECT_EQ(h5::Reader(f, "").read<double>("g/x", 3), (std::vector<double>{1, 2, 3}));
}

TEST(Hdf5File, AFileThatCannotBeCreatedIsOneLineAndHdf5PrintsNothing) {
  // A real library failure (no injection): without the silenced error stack HDF5 prints a dozen
  // lines of its own here.
  ::testing::internal::CaptureStderr();
  const std::string msg = message_of([] { h5::Writer w("/nonexistent-dir/x.h5"); });
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_NE(msg.find("/nonexistent-dir/x.h5: cannot write the file"), std::string::npos) << msg;
}

TEST(Hdf5File, SizeIsCheckedFromTheDataspaceBeforeAllocating) {
  // 1 x 3e9 elements: int(dims) would overflow; the limit check must come first and in 64 bits.
  const fs::path f = scratch_file("huge.h5");
  forged_dataset(f, "phase", {1, 3'000'000'000ULL});
  const h5::Reader r(f, "a phase map");
  const std::string msg = message_of([&] { (void)r.read<std::uint8_t>("phase", 1000); });
  EXPECT_NE(msg.find("phase: dataset has 3000000000 elements, more than the limit of 1000"),
            std::string::npos)
      << msg;
}

TEST(Hdf5File, ElementCountSaturatesInsteadOfOverflowing) {
  EXPECT_EQ(h5::element_count({100000, 100000}), 10'000'000'000ULL);
  EXPECT_EQ(h5::element_count({1ULL << 40, 1ULL << 40}), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(h5::element_count({0, 1ULL << 63, 4}), 0u);
}

TEST(Hdf5File, AStringAttributeThatIsAnArrayOrTooLongIsAnInputError) {
  const fs::path f = scratch_file("strings.h5");
  {
    const hid_t file = H5Fcreate(f.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, 4);
    const hsize_t three = 3;
    const hid_t space = H5Screate_simple(1, &three, nullptr);
    // Three strings of 4 bytes: read into one 4-byte buffer they would overrun it.
    const hid_t a = H5Acreate2(file, "generator", type, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, type, "abc\0def\0ghi");
    H5Aclose(a);
    H5Sclose(space);
    H5Tclose(type);
    H5Fclose(file);
  }
  const h5::Reader r(f, "a phase map");
  EXPECT_NE(message_of([&] {
              (void)r.attribute_string("generator", 100);
            }).find("generator: attribute is not a single string"),
            std::string::npos);
  EXPECT_NE(message_of([&] {
              (void)r.attribute_double("generator");
            }).find("generator: attribute is not a single number"),
            std::string::npos);
}

TEST(Hdf5File, ADirectoryOrForeignFileIsAnInputErrorNotARead) {
  EXPECT_NE(message_of([] {
              h5::Reader r(fs::temp_directory_path(), "a phase map");
            }).find("is not a regular file"),
            std::string::npos);
  const fs::path f = scratch_file("text.h5");
  h5::testing::fail_write_after(0);
  { std::ofstream(f) << "plain text"; }
  EXPECT_NE(message_of([&] { h5::Reader r(f, "a phase map"); }).find("not an HDF5 file"),
            std::string::npos);
}

TEST(PhaseMapLimits, AnOversizedMapIsRefusedFromItsDataspace) {
  // 100 000² pixels (1e10): 130 GB as a PhaseMap. Refused naming the dataset and the limit,
  // before the reader allocates anything (the forged file is a few kB).
  const fs::path f = scratch_file("map_100k.h5");
  forged_dataset(f, "phase", {100000, 100000});
  const std::string msg = message_of([&] { (void)cermet::mixture::read_phase_map_hdf5(f); });
  EXPECT_NE(msg.find(": phase: map of 100000 x 100000 pixels is over the limit of 200000000"),
            std::string::npos)
      << msg;
}
