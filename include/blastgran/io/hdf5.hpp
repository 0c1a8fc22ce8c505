#pragma once
// A minimal HDF5 writer for snapshot frames: one file of groups and contiguous 1D/2D datasets,
// written under a temporary name and renamed into place (as io/atomic_file.hpp does for text),
// so that a crash never leaves a half-written frame. Optional: built only when the build found
// libhdf5 (BLASTGRAN_HAVE_HDF5); without it io::hdf5_available() is false and Hdf5Writer's
// constructor throws InputError saying so.
//
//   io::Hdf5Writer h5(out / "frame_0000.h5");
//   h5.group("grains");
//   h5.dataset("grains/position", {n, 3}, values, io::H5Type::float32);
//   h5.commit();   // close, fsync, rename
#include <blastgran/core/error.hpp>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#ifdef BLASTGRAN_HAVE_HDF5
#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <cstdio>
#include <random>
#endif

namespace blastgran::io {

constexpr bool hdf5_available() {
#ifdef BLASTGRAN_HAVE_HDF5
  return true;
#else
  return false;
#endif
}

/// What a dataset stores (values are handed over as doubles, integers exact up to 2^53).
enum class H5Type { float32, float64, int32, int64, uint8 };

class Hdf5Writer {
 public:
  explicit Hdf5Writer(std::filesystem::path path) : path_(std::move(path)) {
#ifdef BLASTGRAN_HAVE_HDF5
    // ".NAME.tmp.XXXXXX" (6 random letters and digits), as io/atomic_file.hpp names its
    // temporaries: a killed run's leftovers are then removed by io::remove_own_temporaries.
    std::string leaf(".");  // built stepwise: GCC 12's -Wrestrict misfires on "." + string
    leaf += path_.filename().string();
    leaf += ".tmp.";
    std::random_device entropy;
    static constexpr char letters[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
    for (int k = 0; k < 6; ++k) leaf += letters[entropy() % (sizeof letters - 1)];
    temporary_ = path_.parent_path() / leaf;
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors come back as status codes, reported by us
    file_ = H5Fcreate(temporary_.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT);
    require(file_ >= 0, "cannot write '{}': HDF5 could not create the file", temporary_.string());
#else
    fail("cannot write '{}': this blastgran was built without HDF5 (install libhdf5-dev and rebuild)",
         path_.string());
#endif
  }
  Hdf5Writer(const Hdf5Writer&) = delete;
  Hdf5Writer& operator=(const Hdf5Writer&) = delete;
  ~Hdf5Writer() {
#ifdef BLASTGRAN_HAVE_HDF5
    if (file_ >= 0) {  // not committed (an exception on the way): leave nothing behind
      H5Fclose(file_);
      std::remove(temporary_.c_str());
    }
#endif
  }

  void group([[maybe_unused]] const std::string& name) {
#ifdef BLASTGRAN_HAVE_HDF5
    const hid_t g = H5Gcreate2(file_, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    require(g >= 0, "cannot write '{}': HDF5 group '{}'", path_.string(), name);
    H5Gclose(g);
#endif
  }

  /// A dataset of `rows` x `columns` (columns 1: a 1D dataset) from row-major `values`.
  void dataset([[maybe_unused]] const std::string& name, [[maybe_unused]] std::size_t rows,
               [[maybe_unused]] std::size_t columns, [[maybe_unused]] std::span<const double> values,
               [[maybe_unused]] H5Type type) {
#ifdef BLASTGRAN_HAVE_HDF5
    require(values.size() == rows * columns, "HDF5 dataset '{}': {} values for {} x {}", name, values.size(),
            rows, columns);
    const hsize_t dims[2] = {hsize_t(rows), hsize_t(columns)};
    const hid_t space = H5Screate_simple(columns == 1 ? 1 : 2, dims, nullptr);
    const hid_t file_type = type == H5Type::float32   ? H5T_IEEE_F32LE
                            : type == H5Type::float64 ? H5T_IEEE_F64LE
                            : type == H5Type::int32   ? H5T_STD_I32LE
                            : type == H5Type::int64   ? H5T_STD_I64LE
                                                      : H5T_STD_U8LE;
    const hid_t set =
        H5Dcreate2(file_, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    herr_t status = set >= 0 ? 0 : -1;
    if (set >= 0) status = write(set, values, type);
    if (set >= 0) H5Dclose(set);
    H5Sclose(space);
    require(status >= 0, "cannot write '{}': HDF5 dataset '{}' (disk full?)", path_.string(), name);
#endif
  }

  /// Closes the file, makes it durable and renames it over the target.
  void commit() {
#ifdef BLASTGRAN_HAVE_HDF5
    const herr_t status = H5Fclose(file_);
    file_ = -1;
    require(status >= 0, "cannot write '{}': HDF5 could not close the file", temporary_.string());
    const int fd = ::open(temporary_.c_str(), O_RDONLY);
    const bool synced = fd >= 0 && ::fsync(fd) == 0;
    if (fd >= 0) ::close(fd);
    if (!synced || std::rename(temporary_.c_str(), path_.c_str()) != 0) {
      std::remove(temporary_.c_str());
      fail("cannot write '{}': sync or rename of the HDF5 file failed", path_.string());
    }
#endif
  }

 private:
#ifdef BLASTGRAN_HAVE_HDF5
  template <class T>
  static herr_t write_as(hid_t set, hid_t memory_type, std::span<const double> values) {
    const std::vector<T> data(values.begin(), values.end());
    return H5Dwrite(set, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
  }
  static herr_t write(hid_t set, std::span<const double> values, H5Type type) {
    switch (type) {
      case H5Type::float32:
        return write_as<float>(set, H5T_NATIVE_FLOAT, values);
      case H5Type::float64:
        return H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
      case H5Type::int32:
        return write_as<std::int32_t>(set, H5T_NATIVE_INT32, values);
      case H5Type::int64:
        return write_as<std::int64_t>(set, H5T_NATIVE_INT64, values);
      case H5Type::uint8:
        return write_as<std::uint8_t>(set, H5T_NATIVE_UINT8, values);
    }
    return -1;
  }

  std::filesystem::path temporary_;
  hid_t file_ = -1;
#endif
  std::filesystem::path path_;
};

}  // namespace blastgran::io
