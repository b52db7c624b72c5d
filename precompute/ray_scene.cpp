#include "vantage/precompute/ray_scene.h"

#include <embree3/rtcore.h>

#include <cmath>
#include <cstring>
#include <string>

#include "vantage/error.h"

namespace vantage {

namespace {
void onEmbreeError(void* user, RTCError code, const char* message) {
  // Embree calls this synchronously; remember the first message for the throw below.
  auto* last = static_cast<std::string*>(user);
  if (last->empty()) *last = "Embree error " + std::to_string(code) + ": " + (message ? message : "");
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

RayScene::RayScene(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  if (mesh.triangles.empty()) throw Error("cannot build a ray-casting scene without triangles");
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw Error("Embree device could not be created");
  rtcSetDeviceErrorFunction(impl_->device, onEmbreeError, &impl_->error);
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.vertices.size()));
  auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0,
                                                           RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                                           mesh.triangles.size()));
  impl_->check("Embree geometry buffers");
  std::memcpy(v, mesh.vertices.data(), mesh.vertices.size() * 3 * sizeof(float));
  std::memcpy(t, mesh.triangles.data(), mesh.triangles.size() * 3 * sizeof(unsigned));
  rtcCommitGeometry(geom);
  rtcAttachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl_->scene);
  impl_->check("Embree scene build");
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
      t_hit[start + i] = rays[i].hit.geomID == RTC_INVALID_GEOMETRY_ID ? INFINITY : rays[i].ray.tfar;
  }
}

}  // namespace vantage
