#pragma once
/// @file catalog.h
/// The object catalogue (maps/objects.yaml) with its meshes, where vantage finds them by default.
#include <string>

#include "vantage/precompute/scene_objects.h"

namespace vantage::config {

/// The object catalogue `catalog` (default, when empty: the source tree's maps/objects.yaml) with
/// its meshes in `objects_dir` (default, when empty: $VANTAGE_OBJECTS_DIR, else
/// ../shared/data/objects beside the source tree). @throws Error as loadObjectCatalog.
ObjectCatalog loadCatalog(const std::string& catalog, const std::string& objects_dir);

}  // namespace vantage::config
