#pragma once
// The PCL half of vantage::perception (PCD files, segmentation, VFH, the FLANN model store) as a
// plugin that the command line loads the first time a command needs it (dlopen). Linking PCL
// into the command line itself makes every command, PCL or not, spend ~0.14 s at start-up in
// the dynamic loader resolving the 68 libraries PCL's I/O and surface libraries bring (30 of VTK's
// among them); with the plugin only the commands that read clouds or recognise objects pay it.
//
// Both sides are compiled from the same headers by the same compiler in one build, so the table
// holds C++ function pointers and passes C++ values. Exceptions do not cross it: the plugin
// catches them and the table returns the failure, which the command line throws again as its
// own vantage::Error (or std::bad_alloc), so no object with a virtual table made in one image is
// used in the other. Private to perception/; never installed.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "vantage/core/point_cloud.h"
#include "vantage/perception/pcd.h"
#include "vantage/perception/recognize.h"
#include "vantage/perception/segment.h"

namespace vantage::pcl_plugin {

/// Raised when the table changes shape or meaning.
inline constexpr int kVersion = 1;
/// The plugin's one exported symbol: `const Api* vantage_pcl_plugin_api()`.
inline constexpr const char* kEntry = "vantage_pcl_plugin_api";
/// The plugin's file name, beside the executable in a build tree.
inline constexpr const char* kFileName = "libvantage_pcl.so";

/// What a call that failed threw.
struct Failure {
  enum class Kind { kNone, kError, kOutOfMemory, kOther } kind = Kind::kNone;
  std::string message;               ///< Error::what() or std::exception::what()
  std::vector<std::string> options;  ///< Error::options()
};

/// One model store the plugin loaded; opaque to the command line.
struct Store;

/// Every call returns false with *failure filled when what it wraps threw.
struct Api {
  int version;
  uint32_t size;                ///< sizeof(Api) where the plugin was built
  const char* vantage_version;  ///< VANTAGE_VERSION of the plugin's build

  bool (*read_pcd)(Failure*, const std::filesystem::path&, PointCloud*);
  bool (*write_pcd)(Failure*, const std::filesystem::path&, const PointCloud&, PcdEncoding,
                    const std::vector<uint32_t>*);
  bool (*segment_tabletop)(Failure*, const PointCloud&, const SegmentOptions&,
                           TabletopSegmentation*);
  bool (*vfh_signature)(Failure*, const PointCloud&, const std::vector<int32_t>&,
                        const DescriptorOptions&, std::vector<float>*);
  bool (*accumulate_frames)(Failure*, const std::vector<PointCloud>&, Accumulation, double,
                            PointCloud*);

  bool (*store_load)(Failure*, const std::filesystem::path&, Store**);
  void (*store_free)(Store*);
  bool (*store_write)(Failure*, const std::filesystem::path&, const ModelStoreInfo&,
                      const ModelStoreData&, bool);
  const ModelStoreInfo* (*store_info)(const Store*);
  const std::filesystem::path* (*store_dir)(const Store*);
  int64_t (*store_size)(const Store*);
  const float* (*store_signature)(const Store*, int64_t);
  int32_t (*store_label)(const Store*, int64_t);
  bool (*store_class_index)(Failure*, const Store*, const std::string&, int32_t*);
  /// exact: ModelStore::nearestExact, else nearest.
  bool (*store_nearest)(Failure*, const Store*, const float*, int, bool, std::vector<Neighbour>*);
  bool (*store_classify)(Failure*, const Store*, const float*, int, double, Classification*);
};

}  // namespace vantage::pcl_plugin
