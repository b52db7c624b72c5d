#include "vantage/core/sparse.h"

#include <suitesparse/cholmod.h>

#include <climits>
#include <memory>
#include <string>

#include "vantage/core/error.h"

namespace vantage {

namespace {

/// One CHOLMOD workspace per call (cheap next to the transpose itself).
class Cholmod {
 public:
  Cholmod() {
    cholmod_l_start(&c_);
    c_.print = 0;
    c_.error_handler = nullptr;
  }
  ~Cholmod() { cholmod_l_finish(&c_); }
  cholmod_common* get() { return &c_; }

 private:
  cholmod_common c_;
};

}  // namespace

PackedPattern packPattern(const CsrPattern& a) {
  const std::string bad = "sparse matrix: cannot pack an invalid pattern (";
  if (a.rows < 0 || a.cols < 0 || a.cols > INT32_MAX ||
      static_cast<int64_t>(a.indptr.size()) != a.rows + 1 || a.indptr[0] != 0 ||
      static_cast<int64_t>(a.indices.size()) != a.nnz())
    throw Error(bad + "its row pointers do not match its " + std::to_string(a.rows) + " rows)");
  PackedPattern out;
  out.rows = a.rows;
  out.cols = a.cols;
  out.nnz = a.nnz();
  out.offsets.resize(static_cast<size_t>(a.rows) + 1);
  // First the bytes of every row (checking the pattern), then the rows written at their offsets.
  int64_t total = 0;
  for (int64_t r = 0; r < a.rows; ++r) {
    out.offsets[r] = total;
    const int64_t b = a.indptr[r], e = a.indptr[r + 1];
    if (e < b || e > out.nnz) throw Error(bad + "row " + std::to_string(r) + "'s pointers)");
    total += varintBytes(static_cast<uint32_t>(e - b));
    for (int64_t k = b, prev = -1; k < e; prev = a.indices[k++]) {
      if (a.indices[k] <= prev || a.indices[k] >= a.cols)
        throw Error(bad + "row " + std::to_string(r) + " is unsorted or out of range)");
      total += varintBytes(static_cast<uint32_t>(a.indices[k] - prev - 1));
    }
  }
  out.offsets[a.rows] = total;
  out.bytes.resize(static_cast<size_t>(total));
  for (int64_t r = 0; r < a.rows; ++r) {
    uint8_t* p = out.bytes.data() + out.offsets[r];
    const int64_t b = a.indptr[r], e = a.indptr[r + 1];
    p = writeVarint(p, static_cast<uint32_t>(e - b));
    for (int64_t k = b, prev = -1; k < e; prev = a.indices[k++])
      p = writeVarint(p, static_cast<uint32_t>(a.indices[k] - prev - 1));
  }
  return out;
}

CsrPattern unpackPattern(const PackedRows& p) {
  CsrPattern out;
  out.rows = p.rows();
  out.cols = p.cols();
  out.indptr.resize(static_cast<size_t>(out.rows) + 1, 0);
  for (int64_t r = 0; r < out.rows; ++r) out.indptr[r + 1] = out.indptr[r] + p.count(r);
  out.indices.reserve(static_cast<size_t>(out.indptr.back()));
  for (int64_t r = 0; r < out.rows; ++r) p.forEach(r, [&](int32_t c) { out.indices.push_back(c); });
  return out;
}

std::string checkPacked(int64_t rows, int64_t cols, const int64_t* offsets, int64_t n_offsets,
                        const uint8_t* bytes, int64_t n_bytes, int64_t* nnz) {
  if (rows < 0 || n_offsets != rows + 1)
    return "holds " + std::to_string(n_offsets) + " row offsets, not " + std::to_string(rows + 1);
  if (offsets[0] != 0 || offsets[rows] != n_bytes)
    return "row offsets do not run from 0 to its " + std::to_string(n_bytes) + " bytes";
  int64_t entries = 0;
  for (int64_t r = 0; r < rows; ++r) {
    // The message is built only for the row that fails (this loop runs over every row at load).
    const auto at = [r](const std::string& what) {
      return "row " + std::to_string(r) + ": " + what;
    };
    if (offsets[r + 1] < offsets[r] || offsets[r + 1] > n_bytes)
      return at("its offset decreases or runs past the bytes");
    const uint8_t* p = bytes + offsets[r];
    const uint8_t* const end = bytes + offsets[r + 1];
    // One varint of at most 5 bytes inside the row, below 2^31; false when there is none.
    auto next = [&](int64_t* v) {
      *v = 0;
      for (int i = 0; i < 5 && p < end; ++i) {
        const uint8_t b = *p++;
        *v |= static_cast<int64_t>(b & 0x7f) << (7 * i);
        if (b < 0x80) return *v <= INT32_MAX;
      }
      return false;
    };
    int64_t n = 0, c = -1, gap = 0;
    if (!next(&n)) return at("no well-formed entry count");
    for (int64_t k = 0; k < n; ++k) {
      if (!next(&gap)) return at("entry " + std::to_string(k) + " is cut off or malformed");
      c += gap + 1;
      if (c >= cols) return at("a column past the last (" + std::to_string(cols - 1) + ")");
    }
    if (p != end) return at("bytes are left after its " + std::to_string(n) + " entries");
    entries += n;
  }
  *nnz = entries;
  return "";
}

CsrPattern transposePattern(const CsrPattern& a) {
  if (static_cast<int64_t>(a.indptr.size()) != a.rows + 1)
    throw Error("sparse matrix: indptr has " + std::to_string(a.indptr.size()) + " entries for " +
                std::to_string(a.rows) + " rows");
  Cholmod cm;
  // A CSR matrix seen as CSC is its transpose: columns = our rows. Wrap it without values.
  cholmod_sparse* at =
      cholmod_l_allocate_sparse(static_cast<size_t>(a.cols), static_cast<size_t>(a.rows),
                                static_cast<size_t>(a.nnz()), 1, 1, 0, CHOLMOD_PATTERN, cm.get());
  if (!at)
    throw Error("sparse matrix: CHOLMOD could not allocate " + std::to_string(a.nnz()) +
                " entries");
  auto* p = static_cast<SuiteSparse_long*>(at->p);
  auto* i = static_cast<SuiteSparse_long*>(at->i);
  for (int64_t r = 0; r <= a.rows; ++r) p[r] = a.indptr[r];
  for (int64_t n = 0; n < a.nnz(); ++n) i[n] = a.indices[n];
  if (!cholmod_l_check_sparse(at, cm.get())) {
    cholmod_l_free_sparse(&at, cm.get());
    throw Error("sparse matrix: invalid pattern (unsorted or out-of-range column indices)");
  }
  cholmod_sparse* t = cholmod_l_transpose(at, 0, cm.get());  // CSC of A = CSR of Aᵀ
  cholmod_l_free_sparse(&at, cm.get());
  if (!t) throw Error("sparse matrix: CHOLMOD transpose failed");
  CsrPattern out;
  out.rows = a.cols;
  out.cols = a.rows;
  out.indptr.resize(static_cast<size_t>(out.rows) + 1);
  const auto* tp = static_cast<const SuiteSparse_long*>(t->p);
  const auto* ti = static_cast<const SuiteSparse_long*>(t->i);
  for (int64_t r = 0; r <= out.rows; ++r) out.indptr[r] = tp[r];
  out.indices.resize(static_cast<size_t>(out.nnz()));
  for (int64_t n = 0; n < out.nnz(); ++n) out.indices[n] = static_cast<int32_t>(ti[n]);
  cholmod_l_free_sparse(&t, cm.get());
  return out;
}

std::vector<double> multiplyPattern(int64_t rows, int64_t cols, const int64_t* indptr,
                                    const int32_t* indices, const std::vector<double>& x) {
  if (static_cast<int64_t>(x.size()) != cols)
    throw Error("sparse multiply: x has " + std::to_string(x.size()) + " entries, A has " +
                std::to_string(cols) + " columns");
  Cholmod cm;
  const int64_t nnz = indptr[rows];
  // CSR of A is CSC of Aᵀ (cols × rows): multiply with the transpose flag to get A·x.
  cholmod_sparse* at =
      cholmod_l_allocate_sparse(static_cast<size_t>(cols), static_cast<size_t>(rows),
                                static_cast<size_t>(nnz), 1, 1, 0, CHOLMOD_REAL, cm.get());
  if (!at)
    throw Error("sparse multiply: CHOLMOD could not allocate " + std::to_string(nnz) + " entries");
  auto* p = static_cast<SuiteSparse_long*>(at->p);
  auto* i = static_cast<SuiteSparse_long*>(at->i);
  auto* v = static_cast<double*>(at->x);
  for (int64_t r = 0; r <= rows; ++r) p[r] = indptr[r];
  for (int64_t n = 0; n < nnz; ++n) {
    i[n] = indices[n];
    v[n] = 1.0;
  }
  cholmod_dense* X = cholmod_l_allocate_dense(static_cast<size_t>(cols), 1,
                                              static_cast<size_t>(cols), CHOLMOD_REAL, cm.get());
  cholmod_dense* Y = cholmod_l_zeros(static_cast<size_t>(rows), 1, CHOLMOD_REAL, cm.get());
  std::copy(x.begin(), x.end(), static_cast<double*>(X->x));
  double alpha[2] = {1, 0}, beta[2] = {0, 0};
  const int ok = cholmod_l_sdmult(at, 1, alpha, beta, X, Y, cm.get());
  std::vector<double> y(static_cast<double*>(Y->x), static_cast<double*>(Y->x) + rows);
  cholmod_l_free_dense(&X, cm.get());
  cholmod_l_free_dense(&Y, cm.get());
  cholmod_l_free_sparse(&at, cm.get());
  if (!ok) throw Error("sparse multiply: CHOLMOD sdmult failed");
  return y;
}

}  // namespace vantage
