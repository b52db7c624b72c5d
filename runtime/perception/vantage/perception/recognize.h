#pragma once
/// @file recognize.h
/// Object classification (paper §5): a VFH signature (PCL's VFHEstimation) per segmented cluster,
/// matched by K nearest neighbours (FLANN's exact kd-tree, χ² distance) against a model store of
/// signatures rendered and segmented by `vantage train`.
///
/// A model store is a folder vantage writes itself, no HDF5:
/// - `manifest.json`: format version, descriptor options, metric, classes, the objects trained
///   with their mesh hashes, the chosen K and unknown distance (and how each was chosen), and
///   the SHA-256 of every other file;
/// - `signatures.npy` (float32, N × 308), `labels.npy` (int32, N: index into the classes),
///   `views.npy` (float32, N × 5: object index, azimuth deg, distance m, camera height m, points);
/// - `index.flann`: FLANN's single kd-tree over the signatures (exact nearest neighbours).
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "vantage/core/point_cloud.h"
#include "vantage/perception/segment.h"

namespace vantage {

/// VFH's length: 3 × 45 angle bins, 45 distance bins, 128 viewpoint bins.
constexpr int kVfhBins = 308;

struct DescriptorOptions {
  /// Clusters are voxel-downsampled first, so a signature's point counts reflect the object's
  /// surface, not its distance (the Kinect's point density falls with z²). 5 mm keeps a soda
  /// can's curvature at 1–2 m.
  double voxel_m = 0.005;
  /// Radius of the normal estimate (m): 2 cm spans ~4 voxels, enough to average the Kinect's
  /// 2–6 mm depth noise at 1–2 m without rounding a box's edges away.
  double normal_radius_m = 0.02;
  /// VFH's distance (size) component in absolute centimetres (PCL's default leaves it empty):
  /// a 5 cm cube and a 20 cm box have the same shape histogram, and on a table the scale is
  /// known. false: PCL's defaults.
  bool size_component = true;
  int min_points = 20;  ///< fewer voxels than this give no signature
  bool isValid(std::string* error) const;
};

/// The VFH signature (kVfhBins values) of the points `indices` of `cloud`, seen from the cloud's
/// sensor origin (VIEWPOINT). @return empty when fewer than options.min_points voxels remain.
std::vector<float> vfhSignature(const PointCloud& cloud, const std::vector<int32_t>& indices,
                                const DescriptorOptions& options = {});

/// How frames taken from one pose are merged (the paper merges several because single Kinect
/// frames miss parts of small objects and are noisy).
enum class Accumulation {
  /// Organized frames of one size: each pixel the mean of its returns (a pixel with a return in
  /// any frame has one). The result stays organized, so segmentation keeps its image-grid
  /// clustering and its speed; noise falls by √n where every frame returned.
  kPixelMean,
  /// Every point of every frame voxel-downsampled (one centroid per voxel): unorganized, for
  /// frames that do not share a pixel grid.
  kVoxel,
};
/// Merges frames taken from one pose, each in the same frame (e.g. the camera's). kPixelMean
/// falls back to kVoxel when the frames are not organized alike. VIEWPOINT: the first frame's.
/// @throws Error when frames is empty or the voxel is out of (0, 0.1] m.
PointCloud accumulateFrames(const std::vector<PointCloud>& frames,
                            Accumulation mode = Accumulation::kPixelMean, double voxel_m = 0.003);

struct ModelObject {
  std::string name, cls, file, sha256;  ///< file/sha256: the mesh (or primitive text, no hash)
  int64_t views = 0;                    ///< signatures it gave
};

/// What a store holds besides the signatures, as its manifest says.
struct ModelStoreInfo {
  DescriptorOptions descriptor;
  std::vector<std::string> classes;
  std::vector<ModelObject> objects;
  int k = 12;  ///< the K of the K-NN vote (chosen from precision/recall when evaluated)
  std::string k_source = "paper §5 (K = 12); not evaluated";
  double unknown_distance = 0;  ///< a nearest χ² distance above this: "unknown"
  std::string unknown_rule;
  int index_leaf_size = 10;       ///< FLANN's single kd-tree (exact search), points per leaf
  std::string extra_json = "{}";  ///< training and evaluation records (a JSON object)
  /// Read back from the training record: the farthest training view (m; 0 when not recorded).
  double max_training_distance_m = 0;
};

/// The signatures to store, one row of kVfhBins per view.
struct ModelStoreData {
  std::vector<float> signatures;  ///< N × kVfhBins
  std::vector<int32_t> labels;    ///< N, index into info.classes
  std::vector<float> views;       ///< N × 5 (object, azimuth deg, distance m, height m, points)
  int64_t count() const { return static_cast<int64_t>(labels.size()); }
};

struct Neighbour {
  int32_t signature = -1, label = -1;
  float distance = 0;  ///< χ²: Σ (a − b)² / (a + b)
};

struct Classification {
  std::string cls;  ///< the class with most votes, or "unknown"
  int32_t label = -1;
  int votes = 0, k = 0;
  double nearest_distance = 0;
  bool unknown = false;
  std::vector<std::pair<std::string, int>> votes_by_class;  ///< most votes first
};

/// The K-NN vote over `neighbours` (nearest first, as ModelStore::nearest returns them): the class
/// with most votes, ties to the class of the nearer neighbour; "unknown" when the nearest is
/// farther than unknown_distance (or there are none).
Classification voteNeighbours(const std::vector<Neighbour>& neighbours,
                              const std::vector<std::string>& classes, double unknown_distance);

/// A loaded model store with its FLANN index; queries are thread-safe.
class ModelStore {
 public:
  /// Reads and checks a store: the manifest's format version, every file present, its hash as
  /// recorded, shapes and labels in range, then the saved index.
  /// @throws Error naming the file, what is wrong and the fix (retrain with vantage train).
  static ModelStore load(const std::filesystem::path& dir);
  /// Writes a store into the empty folder `dir` (building the index); manifest_only: rewrites
  /// just the manifest of a store written there before (e.g. once K is chosen).
  /// @throws Error on I/O.
  static void write(const std::filesystem::path& dir, const ModelStoreInfo& info,
                    const ModelStoreData& data, bool manifest_only = false);
  /// Whether `dir` looks like a model store (has a manifest naming the format), so that
  /// --force may replace it.
  static bool isStore(const std::filesystem::path& dir);

  ModelStore(ModelStore&&) noexcept;
  ModelStore& operator=(ModelStore&&) noexcept;
  ~ModelStore();

  const ModelStoreInfo& info() const;
  const std::filesystem::path& dir() const;
  int64_t size() const;
  const float* signature(int64_t i) const;
  int32_t label(int64_t i) const;
  /// The class index of `name`. @throws Error listing the store's classes when it has none such.
  int32_t classIndex(const std::string& name) const;
  /// The k nearest signatures to `signature` (kVfhBins values), nearest first.
  std::vector<Neighbour> nearest(const float* signature, int k) const;
  /// The same by brute force over every signature (what the index must agree with).
  std::vector<Neighbour> nearestExact(const float* signature, int k) const;
  /// nearest() then voteNeighbours() with the store's unknown distance (or the given one ≥ 0).
  Classification classify(const float* signature, int k, double unknown_distance = -1) const;

 private:
  struct Impl;
  explicit ModelStore(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// χ² distance between two signatures of n bins (FLANN's ChiSquareDistance).
double chiSquare(const float* a, const float* b, int n = kVfhBins);

/// One cluster of a segmented frame and what a model store takes it for.
struct RecognizedCluster {
  Classification classification;  ///< "unknown" (label −1) also when there is no signature
  bool has_signature = false;     ///< false: too few points for VFH
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< in the cloud's frame
  int64_t points = 0;
  int32_t support = 0;  ///< as TabletopSegmentation::cluster_support
};

/// Every cluster of `s` (segmentTabletop of `cloud`) classified by the store's K-NN vote: what
/// `vantage recognize`, the simulator's recognition and the ROS node report.
/// @param k                K (≤ 0: the store's).
/// @param unknown_distance < 0: the store's.
/// @param[out] seconds     when given, adds "describe" (VFH) and "match" (K-NN) times.
std::vector<RecognizedCluster> classifyClusters(const PointCloud& cloud,
                                                const TabletopSegmentation& s,
                                                const ModelStore& store, int k = 0,
                                                double unknown_distance = -1,
                                                std::map<std::string, double>* seconds = nullptr);

}  // namespace vantage
