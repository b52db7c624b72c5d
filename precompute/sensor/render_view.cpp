#include "vantage/precompute/render_view.h"

#include <cmath>
#include <sstream>

#include "vantage/core/error.h"
#include "vantage/precompute/scene_objects.h"

namespace vantage {

bool isValid(const RenderOptions& o, std::string* error) {
  if (!(o.max_incidence_deg > 0 && o.max_incidence_deg <= 90)) {
    if (error) *error = "max_incidence_deg must be in (0, 90] degrees";
    return false;
  }
  if (error) error->clear();
  return true;
}

void checkViewRequest(const World& world, const CameraMount& mount, const ViewRequest& v) {
  std::string why;
  if (!isValid(v.render, &why)) throw Error(why, {"max_incidence_deg"});
  const Aabb wb = world.bounds();
  const Pose2& p = v.pose;
  if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m) || !std::isfinite(p.yaw_rad) ||
      p.x_m < wb.min.x() || p.x_m > wb.max.x() || p.y_m < wb.min.y() || p.y_m > wb.max.y()) {
    std::ostringstream e;
    e << "pose (" << p.x_m << ", " << p.y_m << ") is off the world (x " << wb.min.x() << " to "
      << wb.max.x() << ", y " << wb.min.y() << " to " << wb.max.y() << " m)";
    throw Error(e.str(), {"pose"});
  }
  if (!(std::abs(mount.pitch_down_deg + v.tilt_deg) < 90))
    throw Error("tilt_deg " + std::to_string(v.tilt_deg) + " turns the camera past straight down",
                {"tilt_deg"});
}

RenderedView renderView(const DepthRenderer& renderer, const World& world, const CameraMount& mount,
                        const ViewRequest& v) {
  checkViewRequest(world, mount, v);
  RenderedView out;
  out.mount = mount;
  if (v.floor_from_world)
    out.mount.floor_height_m = worldFloorHeight(world, v.pose.x_m, v.pose.y_m);
  out.T_map_camera = out.mount.cameraInMap(v.pose, v.tilt_deg);
  out.frame = renderer.render(out.mount.camera, out.T_map_camera, v.render);
  return out;
}

}  // namespace vantage
