#pragma once
/// @file sparse.h
/// Boolean sparse matrices in compressed-row form, with the algebra done by SuiteSparse (CHOLMOD):
/// the visibility matrix V (viewpoints × container cells) and its transpose. The struct is plain
/// C++ (the dense bake and the standalone GPU check use it without CHOLMOD).

#include <cstdint>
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

/// The transpose (CSR of Aᵀ = CSC of A), computed by cholmod_l_transpose; checked with
/// cholmod_l_check_sparse. @throws Error when the input is not a valid sorted pattern.
CsrPattern transposePattern(const CsrPattern& a);

/// y = A · x for a boolean CSR matrix A (rows × cols, entries 1), computed with cholmod_l_sdmult.
std::vector<double> multiplyPattern(int64_t rows, int64_t cols, const int64_t* indptr,
                                    const int32_t* indices, const std::vector<double>& x);

}  // namespace vantage
