// The published Kinect v1 noise models and its disparity quantisation (depth_camera.h).
#include <cmath>
#include <string>

#include "vantage/core/error.h"
#include "vantage/precompute/depth_camera.h"

namespace vantage {

NoiseModel parseNoiseModel(const std::string& name) {
  if (name == "none") return NoiseModel::kNone;
  if (name == "nguyen2012") return NoiseModel::kNguyen2012;
  if (name == "khoshelham2012") return NoiseModel::kKhoshelham2012;
  throw Error("unknown noise model '" + name + "'; use none, nguyen2012 or khoshelham2012");
}

const char* noiseModelName(NoiseModel m) {
  switch (m) {
    case NoiseModel::kNone:
      return "none";
    case NoiseModel::kNguyen2012:
      return "nguyen2012";
    case NoiseModel::kKhoshelham2012:
      return "khoshelham2012";
  }
  return "?";
}

double axialSigmaM(NoiseModel m, double z_m, double theta_rad) {
  switch (m) {
    case NoiseModel::kNone:
      return 0.0;
    case NoiseModel::kNguyen2012: {
      // Nguyen, Izadi, Lovell, "Modeling Kinect Sensor Noise for Improved 3D Reconstruction and
      // Tracking", 3DIMPVT 2012, eq. for σ_z(z, θ): fitted on a plane at 10°–60° and 0.5–3 m.
      double s = 0.0012 + 0.0019 * (z_m - 0.4) * (z_m - 0.4);
      const double kSixty = M_PI / 3.0;
      if (theta_rad > kSixty) {
        const double rest = M_PI / 2.0 - theta_rad;
        s += 0.0001 * theta_rad * theta_rad / (std::sqrt(z_m) * rest * rest);
      }
      return s;
    }
    case NoiseModel::kKhoshelham2012:
      // Khoshelham & Oude Elberink, "Accuracy and Resolution of Kinect Depth Data for Indoor
      // Mapping Applications", Sensors 12:1437 (2012): σ_z = (m / (f·b))·z²·σ_d, numerically
      // 1.425·10⁻³·z² m (≈ 4 cm at 5 m).
      return 1.425e-3 * z_m * z_m;
  }
  return 0.0;
}

double lateralSigmaPx(NoiseModel m, double theta_rad) {
  if (m != NoiseModel::kNguyen2012) return 0.0;
  // Nguyen et al. 2012: σ_L(θ) = 0.8 + 0.035·θ / (π/2 − θ) pixels.
  return 0.8 + 0.035 * theta_rad / (M_PI / 2.0 - theta_rad);
}

double DisparityQuantization::quantize(double z_m) const {
  if (!enabled || !(z_m > 0)) return z_m;
  const double bf = baseline_m * focal_ir_px;
  const double d = bf / z_m;
  const double dq = std::round(d / step_px) * step_px;
  return dq > 0 ? bf / dq : z_m;
}

double DisparityQuantization::depthStepM(double z_m) const {
  return z_m * z_m * step_px / (baseline_m * focal_ir_px);
}

}  // namespace vantage
