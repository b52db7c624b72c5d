// The packed rows of V and Vᵀ (sparse.h, bundle format 2): bytes written by hand from the LEB128
// definition, round trips of random patterns (empty rows, 5-byte columns), the first problem of
// every kind of damaged input named, and no damaged input read past its bytes.
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <functional>
#include <random>
#include <tuple>

#include "vantage/core/error.h"
#include "vantage/core/sparse.h"

namespace vantage {
namespace {

CsrPattern patternOf(int64_t cols, const std::vector<std::vector<int32_t>>& rows) {
  CsrPattern a;
  a.rows = static_cast<int64_t>(rows.size());
  a.cols = cols;
  a.indptr.push_back(0);
  for (const auto& r : rows) {
    a.indices.insert(a.indices.end(), r.begin(), r.end());
    a.indptr.push_back(static_cast<int64_t>(a.indices.size()));
  }
  return a;
}

std::string check(const PackedPattern& p, int64_t* nnz = nullptr) {
  int64_t n = -1;
  const std::string problem =
      checkPacked(p.rows, p.cols, p.offsets.data(), static_cast<int64_t>(p.offsets.size()),
                  p.bytes.data(), static_cast<int64_t>(p.bytes.size()), &n);
  if (nnz) *nnz = n;
  return problem;
}

TEST(PackedRows, BytesAreTheLeb128CountAndGaps) {
  // Row 0 {0, 1, 130, 300}: count 4; 0; gap 1 − 1 = 0; 130 − 1 − 1 = 128 = 0x80 0x01;
  // 300 − 130 − 1 = 169 = 0xA9 0x01. Row 1 empty: count 0. Row 2 {2^31 − 2}: 5 bytes.
  const int32_t big = INT32_MAX - 1;  // 0x7FFFFFFE
  const PackedPattern p = packPattern(patternOf(INT32_MAX, {{0, 1, 130, 300}, {}, {big}}));
  EXPECT_EQ(p.offsets, (std::vector<int64_t>{0, 7, 8, 14}));
  EXPECT_EQ(p.bytes, (std::vector<uint8_t>{4, 0, 0, 0x80, 0x01, 0xA9, 0x01, 0, 1, 0xFE, 0xFF, 0xFF,
                                           0xFF, 0x07}));
  EXPECT_EQ(p.nnz, 5);
  int64_t nnz = 0;
  EXPECT_EQ(check(p, &nnz), "");
  EXPECT_EQ(nnz, 5);
  const PackedRows rows(p);
  EXPECT_EQ(rows.count(0), 4);
  EXPECT_EQ(rows.count(1), 0);
  EXPECT_EQ(rows.row(0), (std::vector<int32_t>{0, 1, 130, 300}));
  EXPECT_EQ(rows.row(2), (std::vector<int32_t>{big}));
  EXPECT_EQ(rows.byteSize(), 8 * 4 + 14);
  // any() stops at the first true answer.
  int calls = 0;
  EXPECT_TRUE(rows.any(0, [&](int32_t c) { return ++calls, c == 1; }));
  EXPECT_EQ(calls, 2);
  EXPECT_FALSE(rows.any(1, [](int32_t) { return true; }));
}

TEST(PackedRows, RandomPatternsRoundTrip) {
  std::mt19937 rng(5);
  for (const auto& [rows, cols, density] : std::vector<std::tuple<int64_t, int64_t, double>>{
           {0, 0, 0.0}, {1, 1, 1.0}, {5, 0, 0.0}, {300, 40, 0.3}, {2000, 70000, 0.002}}) {
    std::vector<std::vector<int32_t>> r(static_cast<size_t>(rows));
    for (int64_t i = 0; i < rows; ++i) {
      if (i % 7 == 2 || cols == 0) continue;  // some empty rows
      std::binomial_distribution<int> n(static_cast<int>(cols), density);
      std::uniform_int_distribution<int32_t> col(0, static_cast<int32_t>(cols - 1));
      for (int k = n(rng); k > 0; --k) r[i].push_back(col(rng));
      std::sort(r[i].begin(), r[i].end());
      r[i].erase(std::unique(r[i].begin(), r[i].end()), r[i].end());
    }
    const CsrPattern a = patternOf(cols, r);
    const PackedPattern p = packPattern(a);
    EXPECT_EQ(check(p), "") << rows << " x " << cols;
    EXPECT_TRUE(unpackPattern(PackedRows(p)) == a) << rows << " x " << cols;
    // One byte an entry where the gaps are below 128 (plus one count byte a row).
    if (cols == 40) {
      EXPECT_EQ(static_cast<int64_t>(p.bytes.size()), a.nnz() + rows);
    }
  }
}

TEST(PackedRows, InvalidPatternsAreNotPacked) {
  EXPECT_THROW(packPattern(patternOf(3, {{0, 3}})), Error);  // a column past the last
  EXPECT_THROW(packPattern(patternOf(9, {{4, 2}})), Error);  // unsorted
  EXPECT_THROW(packPattern(patternOf(9, {{2, 2}})), Error);  // repeated
  CsrPattern a = patternOf(9, {{1}, {2}});
  a.indptr[1] = 5;  // past the entries
  EXPECT_THROW(packPattern(a), Error);
}

TEST(PackedRows, DamagedBytesAreNamedAndNeverReadPastTheEnd) {
  const PackedPattern good = packPattern(patternOf(300, {{0, 1, 130}, {}, {7, 299}}));
  // bytes: row 0 [3, 0, 0, 0x80, 0x01], row 1 [0], row 2 [2, 7, 0xA3, 0x02] (299 − 7 − 1 = 291).
  ASSERT_EQ(check(good), "");
  auto damaged = [&](const std::function<void(PackedPattern&)>& edit) {
    PackedPattern p = good;
    edit(p);
    return check(p);
  };
  EXPECT_EQ(damaged([](PackedPattern& p) { p.offsets.pop_back(); }), "holds 3 row offsets, not 4");
  EXPECT_EQ(damaged([](PackedPattern& p) { p.offsets[3] = 99; }),
            "row offsets do not run from 0 to its 10 bytes");
  EXPECT_EQ(damaged([](PackedPattern& p) { p.offsets[1] = 11; }),
            "row 0: its offset decreases or runs past the bytes");
  EXPECT_EQ(damaged([](PackedPattern& p) { p.offsets[2] = 4; }),
            "row 1: its offset decreases or runs past the bytes");
  EXPECT_EQ(damaged([](PackedPattern& p) { p.bytes[4] = 0x81; }),
            "row 0: entry 2 is cut off or malformed");
  EXPECT_EQ(damaged([](PackedPattern& p) { p.bytes[0] = 4; }),
            "row 0: entry 3 is cut off or malformed");
  EXPECT_EQ(damaged([](PackedPattern& p) { p.bytes[0] = 2; }),
            "row 0: bytes are left after its 2 entries");
  EXPECT_EQ(damaged([](PackedPattern& p) { p.bytes[9] = 0x03; }),  // 291 + 128
            "row 2: a column past the last (299)");
  EXPECT_EQ(damaged([](PackedPattern& p) { p.offsets[2] = 5; }),
            "row 1: no well-formed entry count");
  // A varint of 6 bytes, and one of 5 above 2^31: both refused.
  PackedPattern wide = packPattern(patternOf(INT32_MAX, {{5}}));
  wide.bytes = {1, 0x80, 0x80, 0x80, 0x80, 0x80, 0x01};
  wide.offsets = {0, 7};
  EXPECT_EQ(check(wide), "row 0: entry 0 is cut off or malformed");
  wide.bytes = {1, 0xFF, 0xFF, 0xFF, 0xFF, 0x0F};
  wide.offsets = {0, 6};
  EXPECT_EQ(check(wide), "row 0: entry 0 is cut off or malformed");
  // Every single-byte change of the good bytes: refused or a valid pattern (never a crash, which
  // ASan in CI would report as a read past the bytes).
  for (size_t i = 0; i < good.bytes.size(); ++i)
    for (int v = 0; v < 256; ++v) {
      PackedPattern p = good;
      p.bytes[i] = static_cast<uint8_t>(v);
      int64_t nnz = 0;
      if (check(p, &nnz).empty()) {
        const CsrPattern u = unpackPattern(PackedRows(p));
        EXPECT_EQ(u.nnz(), nnz);
        EXPECT_TRUE(unpackPattern(PackedRows(packPattern(u))) == u);
      }
    }
}

TEST(PackedRows, VarintLengthsChangeAtEachPowerOf128) {
  // A row {v} is its count (1 byte) and the gap v: 1 byte below 2^7, 2 below 2^14, 3 below 2^21,
  // 4 below 2^28, then 5.
  const std::vector<int32_t> values = {0,       127,     128,       16383,     16384,
                                       2097151, 2097152, 268435455, 268435456, INT32_MAX - 1};
  const std::vector<int64_t> sizes = {2, 2, 3, 3, 4, 4, 5, 5, 6, 6};
  std::vector<std::vector<int32_t>> rows;
  for (const int32_t v : values) rows.push_back({v});
  const PackedPattern p = packPattern(patternOf(INT32_MAX, rows));
  for (size_t r = 0; r < values.size(); ++r)
    EXPECT_EQ(p.offsets[r + 1] - p.offsets[r], sizes[r]) << "value " << values[r];
  EXPECT_TRUE(unpackPattern(PackedRows(p)) == patternOf(INT32_MAX, rows));
}

}  // namespace
}  // namespace vantage
