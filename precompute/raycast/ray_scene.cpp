#include "vantage/precompute/ray_scene.h"

#include <embree3/rtcore.h>

#include <cmath>
#include <cstdlib>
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
  int packet = 16;  ///< rays per packet: packetWidth()
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
  void check(const char* what) {
    if (!error.empty()) throw Error(std::string(what) + ": " + error);
  }
};

namespace {
/// The widest packet this CPU runs natively in Embree: 16 with AVX-512, 8 with AVX or AVX2, else
/// 4. A packet wider than the CPU's vectors is split up inside Embree: on an AVX2 CPU, 8-ray
/// packets cast 1.00-1.24x the rays per second of 16-ray ones (bench_bake's second table, the
/// small house, fr_079, the office and the cafeteria).
/// VANTAGE_EMBREE_PACKET=4, 8 or 16 picks one instead (for benchmarks).
int nativePacketWidth(RTCDevice device) {
  if (const char* forced = std::getenv("VANTAGE_EMBREE_PACKET")) {
    const std::string w = forced;
    if (w == "4" || w == "8" || w == "16") return std::stoi(w);
    throw Error("VANTAGE_EMBREE_PACKET is '" + w + "': set it to 4, 8 or 16, or unset it");
  }
  if (rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED)) return 16;
  if (rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED)) return 8;
  return 4;
}

template <typename Index, size_t N>
void buildScene(RayScene::Impl* impl, const std::vector<std::array<float, 3>>& vertices,
                const std::vector<std::array<Index, N>>& prims, RTCGeometryType type) {
  if (prims.empty()) throw Error("cannot build a ray-casting scene without geometry");
  impl->device = rtcNewDevice(nullptr);
  if (!impl->device) throw Error("Embree device could not be created");
  rtcSetDeviceErrorFunction(impl->device, onEmbreeError, &impl->error);
  impl->packet = nativePacketWidth(impl->device);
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
/// Fills an N-ray packet (SoA) with rays start .. start + m − 1 (lanes past m repeat the last ray
/// and are masked off in `valid`); the far distance of ray q is t_far(q).
template <int N, typename Ray, typename TFar>
void fillPacket(Ray& packet, int* valid, const float* origins, const float* directions, int start,
                int m, const TFar& t_far) {
  for (int i = 0; i < N; ++i) {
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

/// Embree's packet types and calls of each width.
template <int N>
struct Packets;
template <>
struct Packets<4> {
  using Ray = RTCRay4;
  using RayHit = RTCRayHit4;
  static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, Ray* r) {
    rtcOccluded4(v, s, c, r);
  }
  static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, RayHit* r) {
    rtcIntersect4(v, s, c, r);
  }
};
template <>
struct Packets<8> {
  using Ray = RTCRay8;
  using RayHit = RTCRayHit8;
  static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, Ray* r) {
    rtcOccluded8(v, s, c, r);
  }
  static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, RayHit* r) {
    rtcIntersect8(v, s, c, r);
  }
};
template <>
struct Packets<16> {
  using Ray = RTCRay16;
  using RayHit = RTCRayHit16;
  static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, Ray* r) {
    rtcOccluded16(v, s, c, r);
  }
  static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, RayHit* r) {
    rtcIntersect16(v, s, c, r);
  }
};

template <int N>
void intersectPackets(RTCScene scene, const float* origins, const float* directions, int n,
                      float t_max, RayScene::Hit* hits) {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) typename Packets<N>::RayHit packet;
  alignas(64) int valid[N];
  for (int start = 0; start < n; start += N) {
    const int m = std::min(N, n - start);
    fillPacket<N>(packet.ray, valid, origins, directions, start, m, [t_max](int) { return t_max; });
    for (int i = 0; i < N; ++i) {
      packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
    Packets<N>::intersect(valid, scene, &ctx, &packet);
    for (int i = 0; i < m; ++i) {
      RayScene::Hit& h = hits[start + i];
      if (packet.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) {
        h = RayScene::Hit{};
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

template <int N>
void occludedPackets(RTCScene scene, const float* origins, const float* directions,
                     const float* t_far, int n, uint8_t* blocked) {
  // Rays of one camera position share their origin and are coherent.
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) typename Packets<N>::Ray packet;
  alignas(64) int valid[N];
  for (int start = 0; start < n; start += N) {
    const int m = std::min(N, n - start);
    fillPacket<N>(packet, valid, origins, directions, start, m,
                  [t_far](int q) { return t_far[q]; });
    Packets<N>::occluded(valid, scene, &ctx, &packet);
    // Embree sets tfar to -inf for occluded rays.
    for (int i = 0; i < m; ++i) blocked[start + i] = packet.tfar[i] < 0.0f ? 1 : 0;
  }
}
}  // namespace

int RayScene::packetWidth() const { return impl_->packet; }

int RayScene::defaultPacketWidth() {
  RTCDevice device = rtcNewDevice(nullptr);
  if (!device) throw Error("Embree device could not be created");
  int width = 0;
  try {
    width = nativePacketWidth(device);
  } catch (...) {
    rtcReleaseDevice(device);
    throw;
  }
  rtcReleaseDevice(device);
  return width;
}

void RayScene::intersect(const float* origins, const float* directions, int n, float t_max,
                         Hit* hits) const {
  switch (impl_->packet) {
    case 4:
      return intersectPackets<4>(impl_->scene, origins, directions, n, t_max, hits);
    case 8:
      return intersectPackets<8>(impl_->scene, origins, directions, n, t_max, hits);
    default:
      return intersectPackets<16>(impl_->scene, origins, directions, n, t_max, hits);
  }
}

void RayScene::occluded(const float* origins, const float* directions, const float* t_far, int n,
                        uint8_t* blocked) const {
  switch (impl_->packet) {
    case 4:
      return occludedPackets<4>(impl_->scene, origins, directions, t_far, n, blocked);
    case 8:
      return occludedPackets<8>(impl_->scene, origins, directions, t_far, n, blocked);
    default:
      return occludedPackets<16>(impl_->scene, origins, directions, t_far, n, blocked);
  }
}

}  // namespace vantage
