#pragma once
/// @file sparse.h
/// Boolean sparse matrices in compressed-row form, with the algebra done by SuiteSparse (CHOLMOD):
/// the visibility matrix V (viewpoints × container cells) and its transpose, and their packed form
/// (PackedPattern: what a bundle stores and the robot reads). The struct is plain
/// C++ (the dense bake and the standalone GPU check use it without CHOLMOD).

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace vantage {

/// The one sparse matrix type of vantage: a pattern-only (boolean) CSR matrix, row r holding
/// columns indices[indptr[r] .. indptr[r+1]), sorted — what scipy.sparse.csr_matrix((ones,
/// indices, indptr), shape=(rows, cols)) takes. V, Vᵀ, a tile's rows and the GPU's output are
/// all this type.
struct CsrPattern {
  int64_t rows = 0, cols = 0;
  std::vector<int64_t> indptr;   ///< rows + 1
  std::vector<int32_t> indices;  ///< nnz
  int64_t nnz() const { return indptr.empty() ? 0 : indptr.back(); }
  bool operator==(const CsrPattern& o) const {
    return rows == o.rows && cols == o.cols && indptr == o.indptr && indices == o.indices;
  }
};

// PackedRows reads eight gap bytes as one little-endian word (as the bundle's .npy arrays are).
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "vantage reads little-endian data");

/// A CsrPattern packed for the bundle and the robot: row r is bytes [offsets[r], offsets[r + 1])
/// of `bytes`, holding its entry count and then each column as its gap − 1 from the one before (the
/// first one's from −1, so the column itself), every number an unsigned LEB128 varint (7 bits a
/// byte, lowest first; the top bit says another byte follows). V's rows are patches of nearby cells
/// and Vᵀ's rows runs of neighbouring viewpoints, so an entry takes 1 byte instead of 4. Read with
/// PackedRows.
struct PackedPattern {
  int64_t rows = 0, cols = 0, nnz = 0;
  std::vector<int64_t> offsets;  ///< rows + 1, from 0 to bytes.size()
  std::vector<uint8_t> bytes;
};

/// Packs `a` on one thread (the bake packs Vᵀ as it transposes V: packTransposed in
/// precompute/bake.h). @throws Error when `a` is not a valid sorted pattern.
PackedPattern packPattern(const CsrPattern& a);

/// The LEB128 length of v: 1 to 5 bytes.
inline int varintBytes(uint32_t v) {
  return 1 + (v >= (1u << 7)) + (v >= (1u << 14)) + (v >= (1u << 21)) + (v >= (1u << 28));
}
/// Writes v as LEB128 at p; @return the byte after it.
inline uint8_t* writeVarint(uint8_t* p, uint32_t v) {
  if (v < 0x80) {  // most gaps: a row's columns are patches of neighbouring cells or viewpoints
    *p++ = static_cast<uint8_t>(v);
    return p;
  }
  for (; v >= 0x80; v >>= 7) *p++ = static_cast<uint8_t>(v | 0x80);
  *p++ = static_cast<uint8_t>(v);
  return p;
}

/// Read access to packed rows wherever they lie (a PackedPattern, a bundle's mapped files). The
/// rows must have passed checkPacked: decoding trusts them.
class PackedRows {
 public:
  PackedRows() = default;
  PackedRows(int64_t rows, int64_t cols, const int64_t* offsets, const uint8_t* bytes)
      : rows_(rows), cols_(cols), offsets_(offsets), bytes_(bytes) {}
  explicit PackedRows(const PackedPattern& p)
      : PackedRows(p.rows, p.cols, p.offsets.data(), p.bytes.data()) {}
  int64_t rows() const { return rows_; }
  int64_t cols() const { return cols_; }
  /// The number of entries of row r (its first varint: no decoding of the columns).
  int64_t count(int64_t r) const {
    const uint8_t* p = bytes_ + offsets_[r];
    return readVarint(p);
  }
  /// Row r's columns, in increasing order.
  std::vector<int32_t> row(int64_t r) const {
    std::vector<int32_t> out;
    out.reserve(static_cast<size_t>(count(r)));
    forEach(r, [&](int32_t c) { out.push_back(c); });
    return out;
  }
  /// Calls f(column) for each entry of row r, in increasing order.
  template <typename F>
  void forEach(int64_t r, F&& f) const {
    any(r, [&](int32_t c) {
      f(c);
      return false;
    });
  }
  /// Calls f(column) in increasing order until it returns true; whether one did.
  template <typename F>
  bool any(int64_t r, F&& f) const {
    const uint8_t* p = bytes_ + offsets_[r];
    int32_t c = -1;
    uint32_t n = readVarint(p);
    while (n > 0) {
      // Eight one-byte gaps at a time while they last (most are: neighbouring cells and views).
      // Eight entries left means at least eight bytes left in the row.
      if (n >= 8) {
        uint64_t w;
        std::memcpy(&w, p, 8);
        if ((w & 0x8080808080808080ull) == 0) {
          for (int i = 0; i < 8; ++i) {
            c += static_cast<int32_t>((w >> (8 * i)) & 0xff) + 1;
            if (f(c)) return true;
          }
          p += 8;
          n -= 8;
          continue;
        }
      }
      c += static_cast<int32_t>(readVarint(p)) + 1;
      if (f(c)) return true;
      --n;
    }
    return false;
  }
  /// Bytes the rows take: offsets and packed bytes.
  int64_t byteSize() const { return 8 * (rows_ + 1) + (rows_ > 0 ? offsets_[rows_] : 0); }

  /// One varint at p (checked ones: at most 5 bytes), p moved past it.
  static uint32_t readVarint(const uint8_t*& p) {
    uint32_t v = *p++;
    if (v < 0x80) return v;
    v &= 0x7f;
    for (int shift = 7;; shift += 7) {
      const uint32_t b = *p++;
      v |= (b & 0x7f) << shift;
      if (b < 0x80) return v;
    }
  }

 private:
  int64_t rows_ = 0, cols_ = 0;
  const int64_t* offsets_ = nullptr;
  const uint8_t* bytes_ = nullptr;
};

/// The plain pattern of packed rows.
CsrPattern unpackPattern(const PackedRows& p);

/// Checks packed rows read from a file before anything decodes them: `n_offsets` = rows + 1 byte
/// offsets from 0 to `n_bytes`, never decreasing; in every row, varints of at most 5 bytes ending
/// inside the row, the row's bytes used exactly, columns in [0, cols) (increasing by
/// construction). Returns "" and the entry count in *nnz, or the first problem found ("row 12:
/// a column past the last (40960)").
std::string checkPacked(int64_t rows, int64_t cols, const int64_t* offsets, int64_t n_offsets,
                        const uint8_t* bytes, int64_t n_bytes, int64_t* nnz);

/// The transpose (CSR of Aᵀ = CSC of A), computed by cholmod_l_transpose; checked with
/// cholmod_l_check_sparse. @throws Error when the input is not a valid sorted pattern.
CsrPattern transposePattern(const CsrPattern& a);

/// y = A · x for a boolean CSR matrix A (rows × cols, entries 1), computed with cholmod_l_sdmult.
std::vector<double> multiplyPattern(int64_t rows, int64_t cols, const int64_t* indptr,
                                    const int32_t* indices, const std::vector<double>& x);

}  // namespace vantage
