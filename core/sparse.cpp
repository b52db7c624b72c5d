#include "vantage/core/sparse.h"

#include <suitesparse/cholmod.h>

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
