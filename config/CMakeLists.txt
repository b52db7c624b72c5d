# vantage::config — what people write for the stages, read strictly: a config file's map: and
# bake: sections, semantics.yaml, the object catalogue and its default places, explored masks as
# files, a robot profile (read by the runtime, vantage/runtime/robot_profile.h) applied to the
# map's and the bake's options, and the JSON records of options and statistics. Above precompute
# and runtime; the command line, Python and the benchmarks use it; it never links tools/ (or
# CLI11): no flags, no printing.
find_package(nlohmann_json REQUIRED)
find_package(yaml-cpp REQUIRED)
vantage_library(config
  catalog.cpp
  config.cpp
  explored_mask.cpp
  provenance.cpp
  semantics.cpp
)
target_link_libraries(vantage_config PUBLIC vantage::precompute vantage::runtime
                      nlohmann_json::nlohmann_json
                      PRIVATE yaml-cpp $<BUILD_INTERFACE:vantage_warnings>)
# The default object catalogue and meshes are found beside the source tree.
target_compile_definitions(vantage_config PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
