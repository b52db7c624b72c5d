#include "vantage/core/npy.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <numeric>
#include <regex>
#include <sstream>

#include "vantage/core/error.h"

namespace vantage {

template <>
const char* npyDtype<float>() {
  return "<f4";
}
template <>
const char* npyDtype<double>() {
  return "<f8";
}
template <>
const char* npyDtype<int32_t>() {
  return "<i4";
}
template <>
const char* npyDtype<int64_t>() {
  return "<i8";
}
template <>
const char* npyDtype<uint8_t>() {
  return "|u1";
}
template <>
const char* npyDtype<uint16_t>() {
  return "<u2";
}
template <>
const char* npyDtype<uint64_t>() {
  return "<u8";
}

int64_t NpyArray::count() const {
  return std::accumulate(shape.begin(), shape.end(), int64_t{1}, std::multiplies<>());
}

namespace {
size_t dtypeBytes(const std::string& dtype) {
  if (dtype.size() < 3) return 0;
  return static_cast<size_t>(std::stoi(dtype.substr(2)));
}
}  // namespace

void writeNpy(const std::filesystem::path& path, const std::string& dtype,
              const std::vector<int64_t>& shape, const void* data, size_t element_bytes) {
  std::ostringstream dict;
  dict << "{'descr': '" << dtype << "', 'fortran_order': False, 'shape': (";
  for (size_t i = 0; i < shape.size(); ++i)
    dict << shape[i] << (shape.size() == 1 ? "," : (i + 1 < shape.size() ? ", " : ""));
  dict << "), }";
  std::string header = dict.str();
  // Magic (6) + version (2) + length (2) + header + '\n', padded to a multiple of 64.
  const size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header += '\n';
  std::ofstream out(path, std::ios::binary);
  if (!out) throw Error(path.string() + ": cannot be created");
  out.write("\x93NUMPY\x01\x00", 8);
  const uint16_t len = static_cast<uint16_t>(header.size());
  const char len_bytes[2] = {static_cast<char>(len & 0xff), static_cast<char>(len >> 8)};
  out.write(len_bytes, 2);
  out << header;
  int64_t count = std::accumulate(shape.begin(), shape.end(), int64_t{1}, std::multiplies<>());
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(count * element_bytes));
  if (!out) throw Error(path.string() + ": write failed (disk full?)");
}

namespace {
/// Parses the header at the start of `in`; leaves the stream at the data.
void readHeader(std::istream& in, const std::filesystem::path& path, std::string* dtype,
                std::vector<int64_t>* shape) {
  char magic[8];
  in.read(magic, 8);
  if (!in || std::string(magic, 6) != "\x93NUMPY")
    throw Error(path.string() + ": not a NumPy .npy file");
  uint32_t len = 0;
  if (magic[6] == 1) {
    unsigned char b[2];
    in.read(reinterpret_cast<char*>(b), 2);
    len = b[0] | (b[1] << 8);
  } else {
    unsigned char b[4];
    in.read(reinterpret_cast<char*>(b), 4);
    len = b[0] | (b[1] << 8) | (b[2] << 16) | (static_cast<uint32_t>(b[3]) << 24);
  }
  std::string header(len, '\0');
  in.read(header.data(), len);
  if (!in) throw Error(path.string() + ": truncated .npy header");
  std::smatch m;
  if (!std::regex_search(header, m, std::regex("'descr':\\s*'([^']+)'")))
    throw Error(path.string() + ": .npy header without descr");
  *dtype = m[1];
  if (header.find("'fortran_order': True") != std::string::npos)
    throw Error(path.string() + ": Fortran-ordered .npy arrays are not supported");
  if (!std::regex_search(header, m, std::regex("'shape':\\s*\\(([^)]*)\\)")))
    throw Error(path.string() + ": .npy header without shape");
  std::string dims = m[1];
  std::stringstream ss(dims);
  std::string item;
  while (std::getline(ss, item, ','))
    if (item.find_first_not_of(" ") != std::string::npos) shape->push_back(std::stoll(item));
}
}  // namespace

NpyArray readNpy(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot be read");
  NpyArray a;
  readHeader(in, path, &a.dtype, &a.shape);
  const size_t bytes = static_cast<size_t>(a.count()) * dtypeBytes(a.dtype);
  a.data.resize(bytes);
  in.read(a.data.data(), static_cast<std::streamsize>(bytes));
  if (static_cast<size_t>(in.gcount()) != bytes)
    throw Error(path.string() + ": truncated .npy data (expected " + std::to_string(bytes) +
                " bytes)");
  return a;
}

MappedNpy::MappedNpy(const std::filesystem::path& path, const std::string& expected_dtype) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot be read");
  readHeader(in, path, &dtype_, &shape_);
  if (!expected_dtype.empty() && dtype_ != expected_dtype)
    throw Error(path.string() + ": dtype " + dtype_ + ", expected " + expected_dtype);
  const auto offset = static_cast<size_t>(in.tellg());
  const int fd = ::open(path.c_str(), O_RDONLY);
  struct stat st {};
  if (fd < 0 || ::fstat(fd, &st) != 0) {
    if (fd >= 0) ::close(fd);
    throw Error(path.string() + ": cannot be opened");
  }
  length_ = static_cast<size_t>(st.st_size);
  const size_t bytes = static_cast<size_t>(count()) * dtypeBytes(dtype_);
  if (offset + bytes > length_) {
    ::close(fd);
    throw Error(path.string() + ": truncated .npy data (expected " + std::to_string(bytes) +
                " bytes)");
  }
  base_ = ::mmap(nullptr, length_, PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);
  if (base_ == MAP_FAILED) {
    base_ = nullptr;
    throw Error(path.string() + ": cannot be mapped into memory");
  }
  data_ = static_cast<const char*>(base_) + offset;
}

MappedNpy::MappedNpy(MappedNpy&& o) noexcept { *this = std::move(o); }

MappedNpy& MappedNpy::operator=(MappedNpy&& o) noexcept {
  if (this != &o) {
    if (base_) ::munmap(base_, length_);
    base_ = o.base_;
    length_ = o.length_;
    data_ = o.data_;
    dtype_ = std::move(o.dtype_);
    shape_ = std::move(o.shape_);
    o.base_ = nullptr;
    o.data_ = nullptr;
    o.length_ = 0;
  }
  return *this;
}

MappedNpy::~MappedNpy() {
  if (base_) ::munmap(base_, length_);
}

int64_t MappedNpy::count() const {
  return std::accumulate(shape_.begin(), shape_.end(), int64_t{1}, std::multiplies<>());
}

}  // namespace vantage
