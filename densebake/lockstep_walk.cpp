#include "vantage/densebake/lockstep_walk.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "vantage/kernels/visibility.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
// GCC 12 warns about the undefined source operand of its own AVX-512 intrinsics
// (_mm512_undefined_epi32, GCC bug 105593): a false positive inside <immintrin.h>.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>
#define VANTAGE_LOCKSTEP_X86 1
#endif

namespace vantage::densebake {

BlockingBits BlockingBits::of(const kernels::OccupancyGridView& view) {
  BlockingBits bits;
  int64_t bricks[3];
  for (int a = 0; a < 3; ++a) {
    bricks[a] = view.blockSize(a);
    bits.lo[a] = view.block_lo[a] * kernels::kBrickVoxels;
    bits.size[a] = bricks[a] * kernels::kBrickVoxels;
  }
  bits.words.assign(static_cast<size_t>((bits.size[0] * bits.size[1] * bits.size[2] + 63) / 64), 0);
  for (int64_t bz = 0; bz < bricks[2]; ++bz)
    for (int64_t by = 0; by < bricks[1]; ++by)
      for (int64_t bx = 0; bx < bricks[0]; ++bx) {
        // The brick's word, as OccupancyGridView::brickOf numbers the bricks of the block: its
        // 16 rows of 4 voxels along x (bits 4r..4r+3 hold row j = r & 3, k = r >> 2), each
        // 4 consecutive bits of the plain grid (nx is a multiple of 4: never split).
        const uint64_t word = view.blockingWord((bz * bricks[1] + by) * bricks[0] + bx);
        if (!word) continue;
        for (int r = 0; r < 16; ++r) {
          const uint64_t row = (word >> (4 * r)) & 15u;
          if (!row) continue;
          const int64_t j = by * 4 + (r & 3), k = bz * 4 + (r >> 2);
          const int64_t at = (k * bits.size[1] + j) * bits.size[0] + bx * 4;
          bits.words[static_cast<size_t>(at >> 6)] |= row << (at & 63);
        }
      }
  return bits;
}

namespace {

/// segmentClear's answer for a walk that ended without meeting a blocking voxel.
bool clearAtEnd(const kernels::OccupancyGridView& view, bool leaves) {
  return !leaves || !view.unknown_occludes;
}

void walkScalar(const kernels::OccupancyGridView& view, const WalkSegment* segs, int64_t n,
                uint8_t* clear) {
  for (int64_t i = 0; i < n; ++i) clear[i] = kernels::segmentClear(view, segs[i].a, segs[i].b);
}

#ifdef VANTAGE_LOCKSTEP_X86

constexpr int kLanes = 8;

/// The lanes' state between the register phases (when a lane ends and takes a new segment).
struct alignas(64) Lanes {
  double t[3][kLanes];      ///< parameter of the next voxel boundary per axis (DBL_MAX: done)
  double delta[3][kLanes];  ///< parameter change of one voxel per axis
  int64_t cell[3][kLanes], end[3][kLanes], step[3][kLanes];
  int64_t stride[3][kLanes];  ///< bit index change of one step per axis
  int64_t bit[kLanes];        ///< the current voxel's bit in BlockingBits::words
  int64_t remaining[kLanes];  ///< steps left to the end voxel
  int64_t segment[kLanes];    ///< which segment the lane walks
  bool leaves[kLanes];        ///< the segment leaves the grid
};

/// The walks' starts of up to kBlock segments (kernels::ddaBegin of each, computed eight at a
/// time by computeStarts), from which the lanes take their next segment.
struct alignas(64) Starts {
  static constexpr int kBlock = 64;
  double t[3][kBlock], delta[3][kBlock];
  int64_t cell[3][kBlock], end[3][kBlock], step[3][kBlock], stride[3][kBlock];
  int64_t bit[kBlock], remaining[kBlock];
  uint8_t inside[kBlock], leaves[kBlock];
  int64_t first = 0;  ///< the segment of slot 0
  int count = 0;      ///< slots filled
  int next = 0;       ///< the next slot to hand out
};

/// GridGeometry::cellOf on eight coordinates: floor((x − origin) / resolution).
__attribute__((target("avx512f,avx512dq"), always_inline)) inline __m512i cellOf(
    const kernels::GridGeometry& g, int ax, __m512d x) {
  const __m512d q = _mm512_div_pd(_mm512_sub_pd(x, _mm512_set1_pd(g.origin_m[ax])),
                                  _mm512_set1_pd(g.resolution_m));
  return _mm512_cvttpd_epi64(_mm512_roundscale_pd(q, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC));
}

/// kernels::ddaBegin for the segments [first, first + count) (count <= Starts::kBlock), eight
/// lanes at a time: the same operations in the same order on each lane (this file is compiled
/// without floating-point contraction, so a · b + c is two roundings here as in the scalar
/// code), branches turned into masks. Slot i of `st` holds segment first + i.
__attribute__((target("avx512f,avx512dq"))) void computeStarts(
    const kernels::OccupancyGridView& view, const BlockingBits& bits, const WalkSegment* segs,
    int64_t first, int count, Starts* st) {
  const kernels::GridGeometry& g = view.grid;
  alignas(64) double a[3][Starts::kBlock], b[3][Starts::kBlock];
  for (int i = 0; i < Starts::kBlock; ++i) {
    const WalkSegment& s = segs[first + (i < count ? i : count - 1)];  // pad with the last
    for (int ax = 0; ax < 3; ++ax) {
      a[ax][i] = s.a[ax];
      b[ax][i] = s.b[ax];
    }
  }
  const __m512d res = _mm512_set1_pd(g.resolution_m), one = _mm512_set1_pd(1.0),
                zero_d = _mm512_setzero_pd(), never = _mm512_set1_pd(DBL_MAX),
                minus_res = _mm512_set1_pd(-g.resolution_m);
  const __m512i zero = _mm512_setzero_si512(), one_i = _mm512_set1_epi64(1);
  const int64_t per_axis[3] = {1, bits.size[0], bits.size[0] * bits.size[1]};
  for (int i0 = 0; i0 < count; i0 += 8) {
    __m512d A[3], B[3], D[3];
    __m512i C[3];
    __mmask8 inside = 0xff;
    __m512d t_exit = one;
    for (int ax = 0; ax < 3; ++ax) {
      A[ax] = _mm512_load_pd(a[ax] + i0);
      B[ax] = _mm512_load_pd(b[ax] + i0);
      C[ax] = cellOf(g, ax, A[ax]);
      D[ax] = _mm512_sub_pd(B[ax], A[ax]);
      inside &= _mm512_cmpge_epi64_mask(C[ax], zero) &
                _mm512_cmplt_epi64_mask(C[ax], _mm512_set1_epi64(g.size[ax]));
      const double lo_s = g.origin_m[ax], hi_s = g.origin_m[ax] + g.size[ax] * g.resolution_m;
      const __m512d lo = _mm512_set1_pd(lo_s), hi = _mm512_set1_pd(hi_s);
      const __mmask8 up =
          _mm512_cmp_pd_mask(D[ax], zero_d, _CMP_GT_OQ) & _mm512_cmp_pd_mask(B[ax], hi, _CMP_GE_OQ);
      const __mmask8 down =
          _mm512_cmp_pd_mask(D[ax], zero_d, _CMP_LT_OQ) & _mm512_cmp_pd_mask(B[ax], lo, _CMP_LT_OQ);
      // fmin(t_exit, x): x is never NaN here (d != 0).
      t_exit =
          _mm512_mask_min_pd(t_exit, up, _mm512_div_pd(_mm512_sub_pd(hi, A[ax]), D[ax]), t_exit);
      t_exit =
          _mm512_mask_min_pd(t_exit, down, _mm512_div_pd(_mm512_sub_pd(lo, A[ax]), D[ax]), t_exit);
    }
    const __mmask8 leaves = _mm512_cmp_pd_mask(t_exit, one, _CMP_LT_OQ);
    __m512i remaining = zero, bit = zero;
    for (int ax = 0; ax < 3; ++ax) {
      const __m512d p = _mm512_mask_add_pd(B[ax], leaves, A[ax], _mm512_mul_pd(t_exit, D[ax]));
      __m512i e = cellOf(g, ax, p);
      e = _mm512_min_epi64(_mm512_max_epi64(e, zero), _mm512_set1_epi64(g.size[ax] - 1));
      const __mmask8 pos = _mm512_cmp_pd_mask(D[ax], zero_d, _CMP_GT_OQ);
      const __mmask8 neg = _mm512_cmp_pd_mask(D[ax], zero_d, _CMP_LT_OQ);
      __m512i step = _mm512_mask_mov_epi64(zero, pos, one_i);
      step = _mm512_mask_mov_epi64(step, neg, _mm512_set1_epi64(-1));
      // t_max: (o + (cell + 1) · r − a) / d going up, (o + cell · r − a) / d going down.
      const __m512i boundary = _mm512_mask_add_epi64(C[ax], pos, C[ax], one_i);
      const __m512d t_max = _mm512_div_pd(
          _mm512_sub_pd(_mm512_add_pd(_mm512_set1_pd(g.origin_m[ax]),
                                      _mm512_mul_pd(_mm512_cvtepi64_pd(boundary), res)),
                        A[ax]),
          D[ax]);
      __m512d delta = _mm512_mask_div_pd(never, pos, res, D[ax]);
      delta = _mm512_mask_div_pd(delta, neg, minus_res, D[ax]);
      // Round-off must not carry an axis past its end voxel.
      const __mmask8 past =
          (pos & _mm512_cmplt_epi64_mask(e, C[ax])) | (neg & _mm512_cmpgt_epi64_mask(e, C[ax])) |
          (static_cast<__mmask8>(~(pos | neg)) & _mm512_cmpneq_epi64_mask(e, C[ax]));
      e = _mm512_mask_mov_epi64(e, past, C[ax]);
      const __m512d t = _mm512_mask_mov_pd(t_max, _mm512_cmpeq_epi64_mask(e, C[ax]), never);
      remaining = _mm512_add_epi64(remaining, _mm512_abs_epi64(_mm512_sub_epi64(e, C[ax])));
      _mm512_store_pd(st->t[ax] + i0, t);
      _mm512_store_pd(st->delta[ax] + i0, delta);
      _mm512_store_si512(st->cell[ax] + i0, C[ax]);
      _mm512_store_si512(st->end[ax] + i0, e);
      _mm512_store_si512(st->step[ax] + i0, step);
      _mm512_store_si512(st->stride[ax] + i0,
                         _mm512_mullo_epi64(step, _mm512_set1_epi64(per_axis[ax])));
    }
    // bit = ((k − lo_k) · ny + (j − lo_j)) · nx + (i − lo_i)
    for (int ax = 2; ax >= 0; --ax) {
      if (ax < 2) bit = _mm512_mullo_epi64(bit, _mm512_set1_epi64(bits.size[ax]));
      bit = _mm512_add_epi64(bit, _mm512_sub_epi64(C[ax], _mm512_set1_epi64(bits.lo[ax])));
    }
    _mm512_store_si512(st->bit + i0, bit);
    _mm512_store_si512(st->remaining + i0, remaining);
    for (int l = 0; l < 8; ++l) {
      st->inside[i0 + l] = (inside >> l) & 1u;
      st->leaves[i0 + l] = (leaves >> l) & 1u;
    }
  }
  st->first = first;
  st->count = count;
  st->next = 0;
}

/// Starts lane `l` on the next segment that needs a walk, from `st` (refilled from `segs` when
/// used up); segments starting outside the grid are answered here. @return false when no
/// segment is left.
__attribute__((target("avx512f,avx512dq"))) bool startLane(const kernels::OccupancyGridView& view,
                                                           const BlockingBits& bits,
                                                           const WalkSegment* segs, int64_t n,
                                                           Starts* st, uint8_t* clear, Lanes* L,
                                                           int l) {
  for (;;) {
    if (st->next == st->count) {
      const int64_t first = st->first + st->count;
      if (first >= n) return false;
      computeStarts(view, bits, segs, first,
                    static_cast<int>(std::min<int64_t>(Starts::kBlock, n - first)), st);
    }
    const int i = st->next++;
    if (!st->inside[i]) {
      clear[st->first + i] = clearAtEnd(view, true);
      continue;
    }
    for (int a = 0; a < 3; ++a) {
      L->t[a][l] = st->t[a][i];
      L->delta[a][l] = st->delta[a][i];
      L->cell[a][l] = st->cell[a][i];
      L->end[a][l] = st->end[a][i];
      L->step[a][l] = st->step[a][i];
      L->stride[a][l] = st->stride[a][i];
    }
    L->bit[l] = st->bit[i];
    L->remaining[l] = st->remaining[i];
    L->segment[l] = st->first + i;
    L->leaves[l] = st->leaves[i];
    return true;
  }
}

/// The lanes' state in registers.
struct LaneRegisters {
  __m512d t[3], delta[3];
  __m512i cell[3], end[3], step[3], stride[3], bit, remaining;

  __attribute__((target("avx512f,avx512dq"), always_inline)) void load(const Lanes& L) {
    for (int a = 0; a < 3; ++a) {
      t[a] = _mm512_load_pd(L.t[a]);
      delta[a] = _mm512_load_pd(L.delta[a]);
      cell[a] = _mm512_load_si512(L.cell[a]);
      end[a] = _mm512_load_si512(L.end[a]);
      step[a] = _mm512_load_si512(L.step[a]);
      stride[a] = _mm512_load_si512(L.stride[a]);
    }
    bit = _mm512_load_si512(L.bit);
    remaining = _mm512_load_si512(L.remaining);
  }
  /// What a step changes (the rest is written only by startLane).
  __attribute__((target("avx512f,avx512dq"), always_inline)) void store(Lanes* L) const {
    for (int a = 0; a < 3; ++a) {
      _mm512_store_pd(L->t[a], t[a]);
      _mm512_store_si512(L->cell[a], cell[a]);
    }
    _mm512_store_si512(L->bit, bit);
    _mm512_store_si512(L->remaining, remaining);
  }
};

/// The AVX-512 walk: per iteration every active lane tests its voxel (one gather), lanes that
/// are blocked or at their end voxel report and restart, the others take one Amanatides–Woo
/// step exactly as firstBlockingVoxel does (the lowest axis on ties; an axis reaching its end
/// voxel gets t = DBL_MAX). Only additions and comparisons: nothing here can be fused.
__attribute__((target("avx512f,avx512dq"))) void walkLockstep(
    const kernels::OccupancyGridView& view, const BlockingBits& bits, const WalkSegment* segs,
    int64_t n, uint8_t* clear) {
  Lanes L;
  std::memset(&L, 0, sizeof L);
  Starts st;
  unsigned active = 0;
  for (int l = 0; l < kLanes; ++l)
    if (startLane(view, bits, segs, n, &st, clear, &L, l)) active |= 1u << l;
  const long long* words = reinterpret_cast<const long long*>(bits.words.data());
  const __m512i one = _mm512_set1_epi64(1), low6 = _mm512_set1_epi64(63),
                zero = _mm512_setzero_si512();
  const __m512d never = _mm512_set1_pd(DBL_MAX);
  LaneRegisters r;
  r.load(L);
  while (active) {
    const __mmask8 on = static_cast<__mmask8>(active);
    const __m512i word =
        _mm512_mask_i64gather_epi64(zero, on, _mm512_srli_epi64(r.bit, 6), words, 8);
    const __mmask8 blocked = _mm512_mask_test_epi64_mask(
        on, _mm512_srlv_epi64(word, _mm512_and_si512(r.bit, low6)), one);
    const __mmask8 at_end = _mm512_mask_cmpeq_epi64_mask(on, r.remaining, zero);
    // The lanes that step: not at their end voxel, and not blocked. Only the rare branch below
    // takes `blocked` into the mask, so the next steps need not wait for the gather.
    __mmask8 go = on & ~at_end;
    if (blocked | at_end) {
      go &= ~blocked;
      r.store(&L);
      for (unsigned m = blocked | at_end; m; m &= m - 1) {
        const int l = kernels::lowestBit(m);
        clear[L.segment[l]] = ((blocked >> l) & 1u) ? 0 : clearAtEnd(view, L.leaves[l]);
        if (!startLane(view, bits, segs, n, &st, clear, &L, l)) active &= ~(1u << l);
      }
      r.load(L);
    }
    // The stepping axis: x when tx <= ty and tx <= tz, else y when ty <= tz, else z.
    const __mmask8 x_le_y = _mm512_mask_cmp_pd_mask(go, r.t[0], r.t[1], _CMP_LE_OQ);
    const __mmask8 mx = _mm512_mask_cmp_pd_mask(x_le_y, r.t[0], r.t[2], _CMP_LE_OQ);
    const __mmask8 rest = go & ~mx;
    const __mmask8 my = _mm512_mask_cmp_pd_mask(rest, r.t[1], r.t[2], _CMP_LE_OQ);
    const __mmask8 ms[3] = {mx, my, static_cast<__mmask8>(rest & ~my)};
    for (int a = 0; a < 3; ++a) {
      r.cell[a] = _mm512_mask_add_epi64(r.cell[a], ms[a], r.cell[a], r.step[a]);
      r.bit = _mm512_mask_add_epi64(r.bit, ms[a], r.bit, r.stride[a]);
      r.t[a] = _mm512_mask_add_pd(r.t[a], ms[a], r.t[a], r.delta[a]);
      r.t[a] = _mm512_mask_mov_pd(r.t[a], _mm512_mask_cmpeq_epi64_mask(ms[a], r.cell[a], r.end[a]),
                                  never);
    }
    r.remaining = _mm512_mask_sub_epi64(r.remaining, go, r.remaining, one);
  }
}

/// The AVX2 walk's lanes between register phases: four segments, each lane's state as the
/// AVX-512 walk's but with steps left per axis (|end − cell|) in place of the cell, its end and
/// its step, so that the state fits AVX2's sixteen registers with the constants.
struct alignas(32) Lanes4 {
  double t[3][4];        ///< parameter of the next voxel boundary per axis (DBL_MAX: done)
  double delta[3][4];    ///< parameter change of one voxel per axis
  int64_t left[3][4];    ///< steps left along each axis to the end voxel
  int64_t stride[3][4];  ///< bit index change of one step per axis
  int64_t bit[4];        ///< the current voxel's bit in BlockingBits::words
  int64_t remaining[4];  ///< steps left to the end voxel (the sum of left)
  int64_t segment[4];    ///< which segment the lane walks
  bool leaves[4];        ///< the segment leaves the grid
};

/// Starts lane `l` on the next segment from *next on that needs a walk: kernels::ddaBegin
/// itself (scalar), so each start is the scalar walk's bit for bit; segments starting outside
/// the grid are answered here. @return false when no segment is left.
bool startLane4(const kernels::OccupancyGridView& view, const BlockingBits& bits,
                const WalkSegment* segs, int64_t n, int64_t* next, uint8_t* clear, Lanes4* L,
                int l) {
  const int64_t per_axis[3] = {1, bits.size[0], bits.size[0] * bits.size[1]};
  for (; *next < n; ++*next) {
    kernels::DdaWalk w;
    if (!kernels::ddaBegin(view.grid, segs[*next].a, segs[*next].b, &w)) {
      clear[*next] = clearAtEnd(view, true);
      continue;
    }
    int64_t bit = 0;
    for (int a = 2; a >= 0; --a) {
      L->t[a][l] = w.t_max[a];
      L->delta[a][l] = w.t_delta[a];
      L->left[a][l] = static_cast<int64_t>(w.end[a] - w.cell[a]) * w.step[a];
      L->stride[a][l] = w.step[a] * per_axis[a];
      bit = bit * (a < 2 ? bits.size[a] : 1) + (w.cell[a] - bits.lo[a]);
    }
    L->bit[l] = bit;
    L->remaining[l] = w.remaining;
    L->segment[l] = *next;
    L->leaves[l] = w.leaves;
    ++*next;
    return true;
  }
  return false;
}

/// The AVX2 lanes' state in registers.
struct Registers4 {
  __m256d t[3], delta[3];
  __m256i left[3], stride[3], bit, remaining;

  __attribute__((target("avx2"), always_inline)) void load(const Lanes4& L) {
    for (int a = 0; a < 3; ++a) {
      t[a] = _mm256_load_pd(L.t[a]);
      delta[a] = _mm256_load_pd(L.delta[a]);
      left[a] = _mm256_load_si256(reinterpret_cast<const __m256i*>(L.left[a]));
      stride[a] = _mm256_load_si256(reinterpret_cast<const __m256i*>(L.stride[a]));
    }
    bit = _mm256_load_si256(reinterpret_cast<const __m256i*>(L.bit));
    remaining = _mm256_load_si256(reinterpret_cast<const __m256i*>(L.remaining));
  }
  /// What a step changes (the rest is written only by startLane4).
  __attribute__((target("avx2"), always_inline)) void store(Lanes4* L) const {
    for (int a = 0; a < 3; ++a) {
      _mm256_store_pd(L->t[a], t[a]);
      _mm256_store_si256(reinterpret_cast<__m256i*>(L->left[a]), left[a]);
    }
    _mm256_store_si256(reinterpret_cast<__m256i*>(L->bit), bit);
    _mm256_store_si256(reinterpret_cast<__m256i*>(L->remaining), remaining);
  }
};

/// All-ones in the 64-bit lanes whose bit is set in m (m < 16).
__attribute__((target("avx2"), always_inline)) inline __m256i laneMask4(unsigned m) {
  return _mm256_sub_epi64(
      _mm256_setzero_si256(),
      _mm256_and_si256(_mm256_srlv_epi64(_mm256_set1_epi64x(m), _mm256_set_epi64x(3, 2, 1, 0)),
                       _mm256_set1_epi64x(1)));
}

/// The lanes as sign bits: bit l set when lane l of x is all-ones.
__attribute__((target("avx2"), always_inline)) inline unsigned signs4(__m256i x) {
  return static_cast<unsigned>(_mm256_movemask_pd(_mm256_castsi256_pd(x)));
}

/// The AVX2 walk: four lanes, otherwise the AVX-512 walk's loop (each lane's voxel tested per
/// iteration, ended lanes report and restart, the others take one Amanatides–Woo step as
/// firstBlockingVoxel does). The masks are vectors of all-ones lanes, so a masked step is an
/// addition of the masked stride and a blend: t + delta is computed in every lane and kept only
/// where the lane steps, the scalar walk's one addition.
__attribute__((target("avx2"))) void walkLockstep4(const kernels::OccupancyGridView& view,
                                                   const BlockingBits& bits,
                                                   const WalkSegment* segs, int64_t n,
                                                   uint8_t* clear) {
  Lanes4 L;
  std::memset(&L, 0, sizeof L);
  int64_t next = 0;
  unsigned active = 0;
  for (int l = 0; l < 4; ++l)
    if (startLane4(view, bits, segs, n, &next, clear, &L, l)) active |= 1u << l;
  const long long* words = reinterpret_cast<const long long*>(bits.words.data());
  const __m256i zero = _mm256_setzero_si256();
  const __m256d never = _mm256_set1_pd(DBL_MAX);
  Registers4 r;
  r.load(L);
  __m256i on = laneMask4(active);
  while (active) {
    // The current voxels' bits, tested by four scalar loads: faster here than AVX2's gather
    // (walk alone 1.18-1.44x the scalar walk, against 1.01-1.29x with the gather, in two
    // alternating runs of each on the small house and the office). A lane that has run dry
    // keeps its last voxel, still inside the words.
    alignas(32) int64_t at[4];
    _mm256_store_si256(reinterpret_cast<__m256i*>(at), r.bit);
    unsigned blocked = 0;
    for (int l = 0; l < 4; ++l)
      blocked |= static_cast<unsigned>((words[at[l] >> 6] >> (at[l] & 63)) & 1) << l;
    blocked &= active;
    const unsigned at_end = signs4(_mm256_cmpeq_epi64(r.remaining, zero)) & active;
    // The lanes that step: active, not at their end voxel and not blocked.
    __m256i go = on;
    if (blocked | at_end) {
      r.store(&L);
      for (unsigned m = blocked | at_end; m; m &= m - 1) {
        const int l = kernels::lowestBit(m);
        clear[L.segment[l]] = ((blocked >> l) & 1u) ? 0 : clearAtEnd(view, L.leaves[l]);
        if (!startLane4(view, bits, segs, n, &next, clear, &L, l)) active &= ~(1u << l);
      }
      r.load(L);
      on = laneMask4(active);
      go = laneMask4(active & ~(blocked | at_end));  // restarted lanes test their first voxel
    }
    // The stepping axis: x when tx <= ty and tx <= tz, else y when ty <= tz, else z.
    const __m256i x_le_y = _mm256_castpd_si256(_mm256_cmp_pd(r.t[0], r.t[1], _CMP_LE_OQ));
    const __m256i x_le_z = _mm256_castpd_si256(_mm256_cmp_pd(r.t[0], r.t[2], _CMP_LE_OQ));
    const __m256i y_le_z = _mm256_castpd_si256(_mm256_cmp_pd(r.t[1], r.t[2], _CMP_LE_OQ));
    const __m256i mx = _mm256_and_si256(go, _mm256_and_si256(x_le_y, x_le_z));
    const __m256i rest = _mm256_andnot_si256(mx, go);
    const __m256i ms[3] = {mx, _mm256_and_si256(rest, y_le_z), _mm256_andnot_si256(y_le_z, rest)};
    for (int a = 0; a < 3; ++a) {
      const __m256d m = _mm256_castsi256_pd(ms[a]);
      r.bit = _mm256_add_epi64(r.bit, _mm256_and_si256(r.stride[a], ms[a]));
      r.left[a] = _mm256_add_epi64(r.left[a], ms[a]);  // all-ones is −1
      r.t[a] = _mm256_blendv_pd(r.t[a], _mm256_add_pd(r.t[a], r.delta[a]), m);
      const __m256i done = _mm256_and_si256(ms[a], _mm256_cmpeq_epi64(r.left[a], zero));
      r.t[a] = _mm256_blendv_pd(r.t[a], never, _mm256_castsi256_pd(done));
    }
    r.remaining = _mm256_add_epi64(r.remaining, go);
  }
}

#endif  // VANTAGE_LOCKSTEP_X86

}  // namespace

int lockstepLanes() {
#ifdef VANTAGE_LOCKSTEP_X86
  static const int lanes = [] {
    __builtin_cpu_init();
    const bool avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
    const bool avx2 = __builtin_cpu_supports("avx2");
    const char* env = std::getenv("VANTAGE_DDA_LOCKSTEP");
    const std::string want = env ? env : "";
    if (want == "0") return 0;
    if (want == "4") return avx2 ? 4 : 0;
    return avx512 ? 8 : (avx2 ? 4 : 0);
  }();
  return lanes;
#else
  return 0;
#endif
}

bool lockstepRuns(int lanes) {
#ifdef VANTAGE_LOCKSTEP_X86
  __builtin_cpu_init();
  if (lanes == 8) return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
  if (lanes == 4) return __builtin_cpu_supports("avx2");
#endif
  return lanes == 0;
}

void segmentsClear(const kernels::OccupancyGridView& view, const BlockingBits& bits,
                   const WalkSegment* segs, int64_t n, uint8_t* clear, int lanes) {
  if (lanes < 0) lanes = lockstepLanes();
  if (!lockstepRuns(lanes))
    throw std::invalid_argument("segmentsClear: this CPU cannot run the walk in " +
                                std::to_string(lanes) + " lanes");
#ifdef VANTAGE_LOCKSTEP_X86
  if (lanes == 8) return walkLockstep(view, bits, segs, n, clear);
  if (lanes == 4) return walkLockstep4(view, bits, segs, n, clear);
#endif
  (void)bits;
  walkScalar(view, segs, n, clear);
}

}  // namespace vantage::densebake
