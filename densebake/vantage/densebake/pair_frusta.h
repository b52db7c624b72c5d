#pragma once
/// @file pair_frusta.h
/// The frustum half of the pair test for many targets seen from one camera centre: what every
/// CPU backend runs for each (position, cell) pair before it casts a ray. On a CPU with AVX2 it
/// tests four targets at a time, each lane doing kernels::pairFrustum's own double operations in
/// its order (no fused multiply-add: the file is compiled without contraction), so each mask and
/// ray is pairFrustum's, bit for bit; elsewhere it calls pairFrustum target by target.

#include <cstdint>

#include "vantage/kernels/visibility.h"

namespace vantage::densebake {

/// How many targets pairFrusta tests at a time on this CPU: 4 (AVX2) or 0 (one by one, with
/// kernels::pairFrustum). VANTAGE_FRUSTUM_LANES=0 in the environment turns the lanes off (for
/// benchmarks and tests).
int frustumLanes();

/// For targets i < n (xyz floats, 3 per target, metres): masks[i] = kernels::pairFrustum(test,
/// c, target i, &rays[i], candidates); rays[i] is written only where masks[i] is not 0.
/// `lanes`: 4 or 0 as frustumLanes() says, −1 frustumLanes(). Throws std::invalid_argument for
/// lanes this CPU cannot run.
void pairFrusta(const kernels::PairTest& test, const double c[3], const float* targets, int64_t n,
                uint64_t candidates, uint64_t* masks, kernels::PairRay* rays, int lanes = -1);

}  // namespace vantage::densebake
