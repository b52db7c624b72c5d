#pragma once
/// @file npy.h
/// NumPy .npy files (format 1.0, little-endian, C order): what numpy.load reads as is.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace vantage {

/// A loaded array: its dtype descriptor ("<f4", "<i4", "<i8", "|u1", ...), shape and raw bytes.
struct NpyArray {
  std::string dtype;
  std::vector<int64_t> shape;
  std::vector<char> data;
  int64_t count() const;
  template <typename T>
  const T* as() const {
    return reinterpret_cast<const T*>(data.data());
  }
};

/// The dtype descriptor of T (float, double, int32_t, int64_t, uint8_t, uint16_t, uint64_t).
template <typename T>
const char* npyDtype();

/// Writes `data` (count = product of shape) as an .npy file. @throws Error on I/O failure.
void writeNpy(const std::filesystem::path& path, const std::string& dtype,
              const std::vector<int64_t>& shape, const void* data, size_t element_bytes);
template <typename T>
void writeNpy(const std::filesystem::path& path, const std::vector<int64_t>& shape,
              const std::vector<T>& data) {
  writeNpy(path, npyDtype<T>(), shape, data.data(), sizeof(T));
}

/// A read-only, memory-mapped .npy array: the data is not copied (what the runtime does with the
/// big visibility arrays). Movable, not copyable.
class MappedNpy {
 public:
  MappedNpy() = default;
  /// @throws Error naming the file when it is missing, not .npy, of another dtype than
  ///         `expected_dtype` (when not empty) or truncated.
  explicit MappedNpy(const std::filesystem::path& path, const std::string& expected_dtype = "");
  MappedNpy(MappedNpy&& o) noexcept;
  MappedNpy& operator=(MappedNpy&& o) noexcept;
  MappedNpy(const MappedNpy&) = delete;
  MappedNpy& operator=(const MappedNpy&) = delete;
  ~MappedNpy();
  const std::string& dtype() const { return dtype_; }
  const std::vector<int64_t>& shape() const { return shape_; }
  int64_t count() const;
  template <typename T>
  const T* as() const {
    return reinterpret_cast<const T*>(data_);
  }

 private:
  void* base_ = nullptr;
  size_t length_ = 0;
  const char* data_ = nullptr;
  std::string dtype_;
  std::vector<int64_t> shape_;
};

/// Reads an .npy file (format 1.x/2.x, C order, little-endian or byte-sized types).
/// @throws Error naming the file when it is missing, not .npy, Fortran-ordered or truncated.
NpyArray readNpy(const std::filesystem::path& path);

}  // namespace vantage
