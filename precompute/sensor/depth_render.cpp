// The depth camera simulation (depth_camera.h): 4×4 pixel tiles as 16-ray Embree packets, one
// seeded random stream per tile row, noise applied to the optical depth.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "vantage/core/error.h"
#include "vantage/precompute/depth_camera.h"
#include "vantage/precompute/ray_scene.h"

namespace vantage {

namespace {

/// SplitMix64 (Steele, Lea, Flood 2014): a small, portable generator, so that a seed gives the
/// same frame on every platform (std::normal_distribution is implementation-defined).
struct SplitMix64 {
  uint64_t state;
  uint64_t next() {
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53; }  // (0, 1)
  /// A standard normal by Box–Muller (both values used).
  double normal() {
    if (has_spare) {
      has_spare = false;
      return spare;
    }
    const double r = std::sqrt(-2.0 * std::log(uniform())), a = 2.0 * M_PI * uniform();
    spare = r * std::sin(a);
    has_spare = true;
    return r * std::cos(a);
  }
  double spare = 0;
  bool has_spare = false;
};

constexpr int kTile = 4;  // 4×4 pixels = one 16-ray packet

}  // namespace

uint64_t mixSeed(uint64_t seed, uint64_t k) {
  SplitMix64 g{seed * 0x9E3779B97F4A7C15ull + k};
  return g.next();
}

struct DepthRenderer::Impl {
  explicit Impl(const World& world) : scene(world.mesh) {
    object_of_triangle.assign(world.mesh.triangles.size(), -1);
    for (size_t o = 0; o < world.objects.size(); ++o) {
      const auto& obj = world.objects[o];
      for (uint32_t t = 0; t < obj.triangle_count; ++t)
        if (obj.first_triangle + t < object_of_triangle.size())
          object_of_triangle[obj.first_triangle + t] = static_cast<int32_t>(o);
    }
  }
  RayScene scene;
  std::vector<int32_t> object_of_triangle;
};

DepthRenderer::DepthRenderer(const World& world) {
  if (world.mesh.triangles.empty())
    throw Error(world.source.string() + ": the world has no triangles to render");
  impl_ = std::make_unique<Impl>(world);
}

DepthRenderer::~DepthRenderer() = default;

namespace {

void checkCameraAndPose(const kernels::PinholeCamera& cam, const Eigen::Isometry3d& T_map_camera) {
  const int w = cam.width_px, h = cam.height_px;
  if (w < 1 || h < 1 || w > 16384 || h > 16384 || !(cam.fx_px > 0) || !(cam.fy_px > 0))
    throw Error("the camera's image size must be 1 to 16384 pixels and its focal lengths > 0");
  if (!T_map_camera.matrix().allFinite() ||
      T_map_camera.translation().cwiseAbs().maxCoeff() > 1e6 ||
      !T_map_camera.linear().isUnitary(1e-6))
    throw Error("the camera pose must be a finite rigid transform within 1000 km of the origin");
}

/// The depth a Kinect reports for a hit at optical depth z_true, at incidence cos_inc: the noise
/// model's axial error and its lateral offsets (lx, ly, metres), drawn in that order, then the
/// disparity quantization.
double noisyDepth(const DepthNoise& noise, const kernels::PinholeCamera& cam, double z_true,
                  double cos_inc, SplitMix64* rng, double* lx, double* ly) {
  double z = z_true;
  if (noise.model != NoiseModel::kNone) {
    const double theta = std::acos(std::min(1.0, cos_inc));
    z += rng->normal() * axialSigmaM(noise.model, z_true, theta);
    const double sl = lateralSigmaPx(noise.model, theta);
    if (sl > 0) {
      *lx = rng->normal() * sl * z_true / cam.fx_px;
      *ly = rng->normal() * sl * z_true / cam.fy_px;
    }
  }
  return noise.quantization.quantize(z);
}

/// One tile's rays: per pixel inside the image its origin, direction, unnormalised camera ray
/// (x/z, y/z, 1) and pixel index.
struct TileRays {
  float origins[3 * 16], dirs[3 * 16];
  double camdir[3 * 16];
  int pixel[16];
};

/// The rays of tile (tx, ty); returns how many.
int tileRays(const kernels::PinholeCamera& cam, const Eigen::Matrix3d& R, const float origin[3],
             int tx, int ty, TileRays* r) {
  const int w = cam.width_px, h = cam.height_px;
  float* const origins = r->origins;
  float* const dirs = r->dirs;
  double* const camdir = r->camdir;
  int* const pixel = r->pixel;
  int m = 0;
  for (int dv = 0; dv < kTile; ++dv)
    for (int du = 0; du < kTile; ++du) {
      const int u = tx * kTile + du, v = ty * kTile + dv;
      if (u >= w || v >= h) continue;
      const double x = (u - cam.cx_px) / cam.fx_px, y = (v - cam.cy_px) / cam.fy_px;
      const Eigen::Vector3d d = (R * Eigen::Vector3d(x, y, 1.0)).normalized();
      for (int k = 0; k < 3; ++k) {
        origins[3 * m + k] = origin[k];
        dirs[3 * m + k] = static_cast<float>(d[k]);
      }
      camdir[3 * m] = x;
      camdir[3 * m + 1] = y;
      camdir[3 * m + 2] = 1.0;
      pixel[m] = v * w + u;
      ++m;
    }
  return m;
}

}  // namespace

RenderedFrame DepthRenderer::render(const kernels::PinholeCamera& cam,
                                    const Eigen::Isometry3d& T_map_camera,
                                    const RenderOptions& options) const {
  const int w = cam.width_px, h = cam.height_px;
  checkCameraAndPose(cam, T_map_camera);
  RenderedFrame f;
  f.cloud.width = w;
  f.cloud.height = h;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  f.cloud.points.assign(static_cast<size_t>(w) * h, {nan, nan, nan});
  f.object_of_pixel.assign(static_cast<size_t>(w) * h, -1);
  const Eigen::Matrix3d R = T_map_camera.linear();
  const Eigen::Vector3d c = T_map_camera.translation();
  const float origin[3] = {static_cast<float>(c.x()), static_cast<float>(c.y()),
                           static_cast<float>(c.z())};
  const double cos_max = std::cos(options.max_incidence_deg * M_PI / 180.0);
  const auto& noise = options.noise;
  // The farthest a point in the depth range can be along any pixel's ray (plus the noise's
  // reach: a hit just beyond the range may be pulled into it).
  const float t_max = static_cast<float>(kernels::maxSeeingDistance(cam) * 1.2 + 0.5);
  const int tiles_x = (w + kTile - 1) / kTile, tiles_y = (h + kTile - 1) / kTile;
  struct Counts {
    int64_t returns = 0, grazing = 0, out_of_range = 0;
  };
  std::vector<Counts> counts(static_cast<size_t>(tiles_y));

  tbb::parallel_for(tbb::blocked_range<int>(0, tiles_y), [&](const tbb::blocked_range<int>& rows) {
    TileRays r;
    float* const origins = r.origins;
    float* const dirs = r.dirs;
    double* const camdir = r.camdir;
    int* const pixel = r.pixel;
    RayScene::Hit hits[16];
    for (int ty = rows.begin(); ty != rows.end(); ++ty) {
      SplitMix64 rng{noise.seed * 0x2545F4914F6CDD1Dull + static_cast<uint64_t>(ty) + 1};
      Counts& n = counts[static_cast<size_t>(ty)];
      for (int tx = 0; tx < tiles_x; ++tx) {
        const int m = tileRays(cam, R, origin, tx, ty, &r);
        impl_->scene.intersect(origins, dirs, m, t_max, hits);
        for (int i = 0; i < m; ++i) {
          const RayScene::Hit& hit = hits[i];
          if (!std::isfinite(hit.t)) continue;
          const double cos_inc =
              std::abs(dirs[3 * i] * hit.normal[0] + dirs[3 * i + 1] * hit.normal[1] +
                       dirs[3 * i + 2] * hit.normal[2]);
          if (cos_inc < cos_max) {
            ++n.grazing;
            continue;
          }
          const double x = camdir[3 * i], y = camdir[3 * i + 1];
          const double z_true = hit.t / std::sqrt(x * x + y * y + 1.0);  // optical depth
          double lx = 0, ly = 0;
          const double z = noisyDepth(noise, cam, z_true, cos_inc, &rng, &lx, &ly);
          if (!(z >= cam.min_range_m && z <= cam.max_range_m)) {
            ++n.out_of_range;
            continue;
          }
          auto& p = f.cloud.points[static_cast<size_t>(pixel[i])];
          p = {static_cast<float>(x * z + lx), static_cast<float>(y * z + ly),
               static_cast<float>(z)};
          f.object_of_pixel[static_cast<size_t>(pixel[i])] =
              hit.primitive < impl_->object_of_triangle.size()
                  ? impl_->object_of_triangle[hit.primitive]
                  : -1;
          ++n.returns;
        }
      }
    }
  });
  f.rays = static_cast<int64_t>(w) * h;
  for (const auto& n : counts) {
    f.returns += n.returns;
    f.grazing += n.grazing;
    f.out_of_range += n.out_of_range;
  }
  return f;
}

PointCloud toMapFrame(const PointCloud& in, const Eigen::Isometry3d& T_map_camera) {
  PointCloud out;
  out.width = in.width;
  out.height = in.height;
  out.points.resize(in.points.size());
  for (size_t i = 0; i < in.points.size(); ++i) {
    const auto& p = in.points[i];
    if (!isFinitePoint(p)) {
      out.points[i] = p;
      continue;
    }
    const Eigen::Vector3d q = T_map_camera * Eigen::Vector3d(p[0], p[1], p[2]);
    out.points[i] = {static_cast<float>(q.x()), static_cast<float>(q.y()),
                     static_cast<float>(q.z())};
  }
  out.sensor_pose = T_map_camera * in.sensor_pose;
  return out;
}

}  // namespace vantage
