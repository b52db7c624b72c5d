#include "vantage/core/npy.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <charconv>
#include <fstream>
#include <numeric>
#include <sstream>

#include "vantage/core/error.h"
#include "vantage/core/file_check.h"
#include "vantage/core/memory.h"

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

/// Bytes per element of the dtypes vantage reads and writes; 0 for any other.
size_t dtypeBytes(const std::string& dtype) {
  static const std::pair<const char*, size_t> known[] = {
      {"<f4", 4}, {"<f8", 8}, {"<i4", 4}, {"<i8", 8}, {"|u1", 1},
      {"<u2", 2}, {"<u8", 8}, {"|i1", 1}, {"<i2", 2}, {"<u4", 4}};
  for (const auto& [name, bytes] : known)
    if (dtype == name) return bytes;
  return 0;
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
  finishWrite(out, path);
}

namespace {

constexpr uint32_t kMaxHeaderBytes = 1 << 16;  // numpy writes < 4 KiB; 64 KiB is generous
constexpr size_t kMaxDims = 8;

/// The header of an .npy file, checked against the file's length: dtype known, shape whole
/// numbers ≥ 0 whose product (in 64 bits, overflow refused) times the element size fits in what
/// follows the header.
struct Header {
  std::string dtype;
  std::vector<int64_t> shape;
  size_t data_offset = 0, data_bytes = 0;
};

/// The text between the quotes or parentheses after `key` in the header's dict, or false.
bool valueAfter(const std::string& header, const std::string& key, char open, char close,
                std::string* out) {
  const auto k = header.find("'" + key + "'");
  if (k == std::string::npos) return false;
  const auto b = header.find(open, k + key.size() + 2);
  if (b == std::string::npos) return false;
  const auto e = header.find(close, b + 1);
  if (e == std::string::npos) return false;
  *out = header.substr(b + 1, e - b - 1);
  return true;
}

Header readHeader(std::istream& in, const std::filesystem::path& path, uint64_t file_bytes) {
  const std::string where = path.string() + ": ";
  const std::string fix = "; re-create it (numpy.save writes what this reads)";
  char magic[8];
  in.read(magic, 8);
  if (!in || std::string(magic, 6) != "\x93NUMPY")
    throw Error(where + "not a NumPy .npy file (no \\x93NUMPY magic)" + fix);
  const int major = static_cast<unsigned char>(magic[6]);
  if (major < 1 || major > 3)
    throw Error(where + ".npy format version " + std::to_string(major) + " is not 1, 2 or 3" + fix);
  uint32_t len = 0;
  unsigned char b[4] = {0, 0, 0, 0};
  const int len_bytes = major == 1 ? 2 : 4;
  in.read(reinterpret_cast<char*>(b), len_bytes);
  len = b[0] | (b[1] << 8) | (b[2] << 16) | (static_cast<uint32_t>(b[3]) << 24);
  const size_t prefix = 8 + static_cast<size_t>(len_bytes);
  if (!in || len > kMaxHeaderBytes || prefix + len > file_bytes)
    throw Error(where + "truncated or corrupt .npy header (" + std::to_string(len) + " bytes)" +
                fix);
  std::string header(len, '\0');
  in.read(header.data(), len);
  if (!in) throw Error(where + "truncated .npy header" + fix);
  Header h;
  if (!valueAfter(header, "descr", '\'', '\'', &h.dtype) || dtypeBytes(h.dtype) == 0) {
    throw Error(where + ".npy dtype '" + printable(h.dtype, 16) +
                "' is not one vantage reads (little-endian ints, unsigned ints and floats)" + fix);
  }
  if (header.find("'fortran_order'") == std::string::npos)
    throw Error(where + ".npy header without fortran_order" + fix);
  if (header.find("'fortran_order': True") != std::string::npos)
    throw Error(where + "Fortran-ordered .npy arrays are not supported; save it C-ordered");
  std::string dims;
  if (!valueAfter(header, "shape", '(', ')', &dims))
    throw Error(where + ".npy header without a shape" + fix);
  uint64_t count = 1;
  size_t i = 0;
  while (i < dims.size()) {
    while (i < dims.size() && (dims[i] == ' ' || dims[i] == ',')) ++i;
    if (i == dims.size()) break;
    int64_t d = 0;
    const auto [end, ec] = std::from_chars(dims.data() + i, dims.data() + dims.size(), d);
    if (ec != std::errc() || d < 0 || h.shape.size() == kMaxDims)
      throw Error(where + ".npy shape (" + printable(dims, 64) +
                  ") is not up to 8 whole numbers ≥ 0 that fit 64 bits" + fix);
    h.shape.push_back(d);
    if (__builtin_mul_overflow(count, static_cast<uint64_t>(d), &count))
      count = UINT64_MAX;  // refused just below
    i = static_cast<size_t>(end - dims.data());
    if (i < dims.size() && dims[i] != ',' && dims[i] != ' ')
      throw Error(where + ".npy shape (" + printable(dims, 64) +
                  ") is not a tuple of whole numbers" + fix);
  }
  h.data_offset = prefix + len;
  const size_t element = dtypeBytes(h.dtype);
  uint64_t bytes = 0;
  if (__builtin_mul_overflow(count, static_cast<uint64_t>(element), &bytes) ||
      bytes > file_bytes - h.data_offset) {
    std::ostringstream shape;
    for (size_t k = 0; k < h.shape.size(); ++k) shape << (k ? " × " : "") << h.shape[k];
    throw Error(where + "truncated .npy data: shape " + shape.str() + " of " + h.dtype + " needs " +
                bytesText(static_cast<double>(count) * static_cast<double>(element)) +
                ", the file holds " + bytesText(static_cast<double>(file_bytes - h.data_offset)) +
                fix);
  }
  if (bytes != file_bytes - h.data_offset)
    throw Error(where + ".npy file holds " +
                bytesText(static_cast<double>(file_bytes - h.data_offset - bytes)) +
                " after its data (numpy.save writes none)" + fix);
  h.data_bytes = static_cast<size_t>(bytes);
  return h;
}

}  // namespace

NpyArray readNpy(const std::filesystem::path& path) {
  const uint64_t file_bytes = regularFileSize(path, ".npy array");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot be read");
  const Header h = readHeader(in, path, file_bytes);
  NpyArray a;
  a.dtype = h.dtype;
  a.shape = h.shape;
  a.data.resize(h.data_bytes);
  in.read(a.data.data(), static_cast<std::streamsize>(h.data_bytes));
  if (static_cast<size_t>(in.gcount()) != h.data_bytes)
    throw Error(path.string() + ": truncated .npy data (expected " + std::to_string(h.data_bytes) +
                " bytes)");
  return a;
}

MappedNpy::MappedNpy(const std::filesystem::path& path, const std::string& expected_dtype) {
  const uint64_t file_bytes = regularFileSize(path, ".npy array");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot be read");
  Header h = readHeader(in, path, file_bytes);
  if (!expected_dtype.empty() && h.dtype != expected_dtype)
    throw Error(path.string() + ": dtype " + h.dtype + ", expected " + expected_dtype +
                "; re-run vantage bake to make it");
  if (h.data_offset % dtypeBytes(h.dtype) != 0)
    throw Error(path.string() + ": .npy data starts at byte " + std::to_string(h.data_offset) +
                ", not aligned to its " + h.dtype + " elements; re-create it with numpy.save");
  const int fd = ::open(path.c_str(), O_RDONLY);
  struct stat st {};
  if (fd < 0 || ::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) ||
      static_cast<uint64_t>(st.st_size) != file_bytes) {
    if (fd >= 0) ::close(fd);
    throw Error(path.string() + ": cannot be opened (or it changed while being read)");
  }
  length_ = static_cast<size_t>(st.st_size);
  base_ = ::mmap(nullptr, length_, PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);
  if (base_ == MAP_FAILED) {
    base_ = nullptr;
    throw Error(path.string() + ": cannot be mapped into memory");
  }
  data_ = static_cast<const char*>(base_) + h.data_offset;
  dtype_ = std::move(h.dtype);
  shape_ = std::move(h.shape);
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
