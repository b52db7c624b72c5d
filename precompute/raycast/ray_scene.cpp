#include "vantage/precompute/ray_scene.h"

#include <embree3/rtcore.h>

#include <cmath>
#include <cstring>
#include <string>

#include "vantage/core/error.h"

namespace vantage {

namespace {
void onEmbreeError(void* user, RTCError code, const char* message) {
  // Embree calls this synchronously; remember the first message for the throw below.
  auto* last = static_cast<std::string*>(user);
  if (last->empty())
    *last = "Embree error " + std::to_string(code) + ": " + (message ? message : "");
}
}  // namespace

struct RayScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::string error;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
  void check(const char* what) {
    if (!error.empty()) throw Error(std::string(what) + ": " + error);
  }
};

namespace {
template <typename Index, size_t N>
void buildScene(RayScene::Impl* impl, const std::vector<std::array<float, 3>>& vertices,
                const std::vector<std::array<Index, N>>& prims, RTCGeometryType type) {
  if (prims.empty()) throw Error("cannot build a ray-casting scene without geometry");
  impl->device = rtcNewDevice(nullptr);
  if (!impl->device) throw Error("Embree device could not be created");
  rtcSetDeviceErrorFunction(impl->device, onEmbreeError, &impl->error);
  impl->scene = rtcNewScene(impl->device);
  rtcSetSceneBuildQuality(impl->scene, RTC_BUILD_QUALITY_MEDIUM);
  RTCGeometry geom = rtcNewGeometry(impl->device, type);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), vertices.size()));
  auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_INDEX, 0, N == 3 ? RTC_FORMAT_UINT3 : RTC_FORMAT_UINT4,
      N * sizeof(unsigned), prims.size()));
  impl->check("Embree geometry buffers");
  std::memcpy(v, vertices.data(), vertices.size() * 3 * sizeof(float));
  std::memcpy(t, prims.data(), prims.size() * N * sizeof(unsigned));
  rtcCommitGeometry(geom);
  rtcAttachGeometry(impl->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl->scene);
  impl->check("Embree scene build");
}
}  // namespace

RayScene::RayScene(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  buildScene(impl_.get(), mesh.vertices, mesh.triangles, RTC_GEOMETRY_TYPE_TRIANGLE);
}

RayScene::RayScene(const QuadMesh& mesh) : impl_(std::make_unique<Impl>()) {
  buildScene(impl_.get(), mesh.vertices, mesh.quads, RTC_GEOMETRY_TYPE_QUAD);
}

RayScene::~RayScene() = default;

void RayScene::intersect(const float* origins, const float* directions, int n, float t_max,
                         float* t_hit) const {
  constexpr int kBatch = 256;
  RTCRayHit rays[kBatch];
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // rays of one scan share an origin
  for (int start = 0; start < n; start += kBatch) {
    const int m = std::min(kBatch, n - start);
    for (int i = 0; i < m; ++i) {
      const float* o = origins + 3 * (start + i);
      const float* d = directions + 3 * (start + i);
      RTCRayHit& r = rays[i];
      r.ray.org_x = o[0];
      r.ray.org_y = o[1];
      r.ray.org_z = o[2];
      r.ray.dir_x = d[0];
      r.ray.dir_y = d[1];
      r.ray.dir_z = d[2];
      r.ray.tnear = 0.0f;
      r.ray.tfar = t_max;
      r.ray.time = 0.0f;
      r.ray.mask = 0xFFFFFFFFu;
      r.ray.id = static_cast<unsigned>(i);
      r.ray.flags = 0;
      r.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      r.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect1M(impl_->scene, &ctx, rays, static_cast<unsigned>(m), sizeof(RTCRayHit));
    for (int i = 0; i < m; ++i)
      t_hit[start + i] =
          rays[i].hit.geomID != RTC_INVALID_GEOMETRY_ID ? rays[i].ray.tfar : INFINITY;
  }
}

namespace {
/// Fills a 16-ray packet (SoA) with rays start .. start + m − 1 (lanes past m repeat the last ray
/// and are masked off in `valid`); the far distance of ray q is t_far(q).
template <typename TFar>
void fillPacket(RTCRay16& packet, int* valid, const float* origins, const float* directions,
                int start, int m, const TFar& t_far) {
  for (int i = 0; i < 16; ++i) {
    const int q = start + std::min(i, m - 1);
    valid[i] = i < m ? -1 : 0;
    packet.org_x[i] = origins[3 * q];
    packet.org_y[i] = origins[3 * q + 1];
    packet.org_z[i] = origins[3 * q + 2];
    packet.dir_x[i] = directions[3 * q];
    packet.dir_y[i] = directions[3 * q + 1];
    packet.dir_z[i] = directions[3 * q + 2];
    packet.tnear[i] = 0.0f;
    packet.tfar[i] = t_far(q);
    packet.time[i] = 0.0f;
    packet.mask[i] = 0xFFFFFFFFu;
    packet.id[i] = static_cast<unsigned>(i);
    packet.flags[i] = 0;
  }
}
}  // namespace

void RayScene::intersect(const float* origins, const float* directions, int n, float t_max,
                         Hit* hits) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRayHit16 packet;
  alignas(64) int valid[16];
  for (int start = 0; start < n; start += 16) {
    const int m = std::min(16, n - start);
    fillPacket(packet.ray, valid, origins, directions, start, m, [t_max](int) { return t_max; });
    for (int i = 0; i < 16; ++i) {
      packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, impl_->scene, &ctx, &packet);
    for (int i = 0; i < m; ++i) {
      Hit& h = hits[start + i];
      if (packet.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) {
        h = Hit{};
        continue;
      }
      const float nx = packet.hit.Ng_x[i], ny = packet.hit.Ng_y[i], nz = packet.hit.Ng_z[i];
      const float len = std::sqrt(nx * nx + ny * ny + nz * nz);
      const float inv = len > 0.0f ? 1.0f / len : 0.0f;
      h.t = packet.ray.tfar[i];
      h.normal[0] = nx * inv;
      h.normal[1] = ny * inv;
      h.normal[2] = nz * inv;
      h.primitive = packet.hit.primID[i];
    }
  }
}

void RayScene::occluded(const float* origins, const float* directions, const float* t_far, int n,
                        uint8_t* blocked) const {
  // 16-ray packets (SoA): rays of one camera position share their origin and are coherent.
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRay16 packet;
  alignas(64) int valid[16];
  for (int start = 0; start < n; start += 16) {
    const int m = std::min(16, n - start);
    fillPacket(packet, valid, origins, directions, start, m, [t_far](int q) { return t_far[q]; });
    rtcOccluded16(valid, impl_->scene, &ctx, &packet);
    // Embree sets tfar to -inf for occluded rays.
    for (int i = 0; i < m; ++i) blocked[start + i] = packet.tfar[i] < 0.0f ? 1 : 0;
  }
}

}  // namespace vantage
