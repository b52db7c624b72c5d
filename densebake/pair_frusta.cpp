#include "vantage/densebake/pair_frusta.h"

#include <cstdlib>
#include <stdexcept>
#include <string>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define VANTAGE_FRUSTA_X86 1
#endif

namespace vantage::densebake {

namespace {

void frustaScalar(const kernels::PairTest& t, const double c[3], const float* targets, int64_t n,
                  uint64_t candidates, uint64_t* masks, kernels::PairRay* rays) {
  for (int64_t i = 0; i < n; ++i) {
    const double x[3] = {targets[3 * i], targets[3 * i + 1], targets[3 * i + 2]};
    masks[i] = kernels::pairFrustum(t, c, x, &rays[i], candidates);
  }
}

#ifdef VANTAGE_FRUSTA_X86

/// a · b + c · d + e · f as pairFrustum rounds it: ((a·b + c·d) + e·f), no fused steps.
__attribute__((target("avx2"), always_inline)) inline __m256d dot3(__m256d a, __m256d b, __m256d c,
                                                                   __m256d d, __m256d e,
                                                                   __m256d f) {
  return _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(a, b), _mm256_mul_pd(c, d)),
                       _mm256_mul_pd(e, f));
}

/// pairFrustum on four targets at a time. Each lane: v = target − c; out of range (beyond the
/// reach or nearer than the minimum range) → 0; frustumMask's incidence test → 0; else one bit
/// per candidate orientation whose inFrustum holds. Lanes past n repeat the last target and are
/// not stored.
__attribute__((target("avx2"))) void frusta4(const kernels::PairTest& t, const double c[3],
                                             const float* targets, int64_t n, uint64_t candidates,
                                             uint64_t* masks, kernels::PairRay* rays) {
  const kernels::PinholeCamera& cam = t.camera;
  if (t.orientations < 64) candidates &= (uint64_t{1} << t.orientations) - 1;
  const __m256d cx = _mm256_set1_pd(c[0]), cy = _mm256_set1_pd(c[1]), cz = _mm256_set1_pd(c[2]);
  const __m256d reach2 = _mm256_set1_pd(t.reach_m * t.reach_m);
  const __m256d min2 = _mm256_set1_pd(cam.min_range_m * cam.min_range_m);
  const __m256d sin2 = _mm256_set1_pd(t.sin_incidence * t.sin_incidence);
  const __m256d zero = _mm256_setzero_pd();
  const __m256d min_range = _mm256_set1_pd(cam.min_range_m);
  const __m256d max_range = _mm256_set1_pd(cam.max_range_m);
  const __m256d fx = _mm256_set1_pd(cam.fx_px), fy = _mm256_set1_pd(cam.fy_px);
  // inFrustum's image bounds, evaluated as it evaluates them.
  const __m256d left = _mm256_set1_pd(-0.5 - cam.cx_px);
  const __m256d right = _mm256_set1_pd(cam.width_px - 0.5 - cam.cx_px);
  const __m256d up = _mm256_set1_pd(-0.5 - cam.cy_px);
  const __m256d down = _mm256_set1_pd(cam.height_px - 0.5 - cam.cy_px);
  for (int64_t i = 0; i < n; i += 4) {
    // The four targets' coordinates straight into registers (through memory, four scalar
    // stores and a vector load would stall on store forwarding).
    const float* q0 = targets + 3 * i;
    const float* q1 = targets + 3 * (i + 1 < n ? i + 1 : n - 1);
    const float* q2 = targets + 3 * (i + 2 < n ? i + 2 : n - 1);
    const float* q3 = targets + 3 * (i + 3 < n ? i + 3 : n - 1);
    const __m256d vx = _mm256_sub_pd(_mm256_cvtps_pd(_mm_setr_ps(q0[0], q1[0], q2[0], q3[0])), cx);
    const __m256d vy = _mm256_sub_pd(_mm256_cvtps_pd(_mm_setr_ps(q0[1], q1[1], q2[1], q3[1])), cy);
    const __m256d vz = _mm256_sub_pd(_mm256_cvtps_pd(_mm_setr_ps(q0[2], q1[2], q2[2], q3[2])), cz);
    const __m256d d2 = dot3(vx, vx, vy, vy, vz, vz);
    // In range, seen from above (−v_z ≥ 0) and not grazing (v_z² ≥ sin²·d²): the lanes that
    // pairFrustum and frustumMask do not return 0 for before the orientations.
    __m256d live =
        _mm256_and_pd(_mm256_cmp_pd(d2, reach2, _CMP_LE_OQ), _mm256_cmp_pd(d2, min2, _CMP_GE_OQ));
    live = _mm256_and_pd(live, _mm256_cmp_pd(_mm256_sub_pd(zero, vz), zero, _CMP_GE_OQ));
    live = _mm256_and_pd(live,
                         _mm256_cmp_pd(_mm256_mul_pd(vz, vz), _mm256_mul_pd(sin2, d2), _CMP_GE_OQ));
    // The scalar tests are `d2 > reach² || d2 < min²` and `-v_z < 0 || v_z² < sin²·d²`: the
    // negations above are exact for NaN too (ordered comparisons are false on NaN, so NaN
    // lanes are dead in both).
    uint64_t lane_mask[4] = {0, 0, 0, 0};
    const int live_bits = _mm256_movemask_pd(live);
    if (live_bits) {
      for (uint64_t m = candidates; m; m &= m - 1) {
        const int o = kernels::lowestBit(m);
        const kernels::CameraAxes& ax = t.axes[o];
        const __m256d z = dot3(vx, _mm256_set1_pd(ax.forward[0]), vy, _mm256_set1_pd(ax.forward[1]),
                               vz, _mm256_set1_pd(ax.forward[2]));
        const __m256d in_depth = _mm256_and_pd(_mm256_cmp_pd(z, min_range, _CMP_GE_OQ),
                                               _mm256_cmp_pd(z, max_range, _CMP_LE_OQ));
        const __m256d x =
            _mm256_mul_pd(fx, dot3(vx, _mm256_set1_pd(ax.right[0]), vy, _mm256_set1_pd(ax.right[1]),
                                   vz, _mm256_set1_pd(ax.right[2])));
        const __m256d y =
            _mm256_mul_pd(fy, dot3(vx, _mm256_set1_pd(ax.down[0]), vy, _mm256_set1_pd(ax.down[1]),
                                   vz, _mm256_set1_pd(ax.down[2])));
        __m256d in_image = _mm256_and_pd(_mm256_cmp_pd(x, _mm256_mul_pd(left, z), _CMP_GE_OQ),
                                         _mm256_cmp_pd(x, _mm256_mul_pd(right, z), _CMP_LT_OQ));
        in_image = _mm256_and_pd(in_image, _mm256_cmp_pd(y, _mm256_mul_pd(up, z), _CMP_GE_OQ));
        in_image = _mm256_and_pd(in_image, _mm256_cmp_pd(y, _mm256_mul_pd(down, z), _CMP_LT_OQ));
        const uint64_t seen = static_cast<uint64_t>(
            _mm256_movemask_pd(_mm256_and_pd(in_depth, in_image)) & live_bits);
        for (int l = 0; l < 4; ++l) lane_mask[l] |= ((seen >> l) & 1u) << o;
      }
    }
    alignas(32) double v[3][4], dist[4];
    bool any = false;
    for (int l = 0; l < 4 && i + l < n; ++l) {
      masks[i + l] = lane_mask[l];
      any = any || lane_mask[l];
    }
    if (!any) continue;
    _mm256_store_pd(v[0], vx);
    _mm256_store_pd(v[1], vy);
    _mm256_store_pd(v[2], vz);
    _mm256_store_pd(dist, _mm256_sqrt_pd(d2));
    for (int l = 0; l < 4 && i + l < n; ++l) {
      if (!lane_mask[l]) continue;
      kernels::PairRay& r = rays[i + l];
      for (int a = 0; a < 3; ++a) r.v[a] = v[a][l];
      r.distance_m = dist[l];
    }
  }
}

#endif

bool lanesRun(int lanes) {
#ifdef VANTAGE_FRUSTA_X86
  __builtin_cpu_init();
  if (lanes == 4) return __builtin_cpu_supports("avx2");
#endif
  return lanes == 0;
}

}  // namespace

int frustumLanes() {
  static const int lanes = [] {
    const char* env = std::getenv("VANTAGE_FRUSTUM_LANES");
    if (env && std::string(env) == "0") return 0;
    return lanesRun(4) ? 4 : 0;
  }();
  return lanes;
}

void pairFrusta(const kernels::PairTest& test, const double c[3], const float* targets, int64_t n,
                uint64_t candidates, uint64_t* masks, kernels::PairRay* rays, int lanes) {
  // frustumLanes() is known to run (and cached: this is called once per run of cells); a lane
  // count asked for is checked.
  if (lanes < 0)
    lanes = frustumLanes();
  else if (!lanesRun(lanes))
    throw std::invalid_argument("pairFrusta: this CPU cannot test " + std::to_string(lanes) +
                                " targets at a time");
  if (n <= 0) return;
#ifdef VANTAGE_FRUSTA_X86
  if (lanes == 4) return frusta4(test, c, targets, n, candidates, masks, rays);
#endif
  frustaScalar(test, c, targets, n, candidates, masks, rays);
}

}  // namespace vantage::densebake
