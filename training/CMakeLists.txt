# vantage::training — recognition's training and testing (paper §5.1–5.2): views of catalogue
# objects rendered on a table with the depth camera and its noise, segmented and described as the
# robot does (train.h), test scenes disjoint from training scored for precision and recall
# against K, and the model store's rules: the unknown distance, K from the curves, the store
# written with its plots and records (store.h). Above precompute (the renderer) and perception;
# the command line's `vantage train`, the simulator, the benchmarks and the tests use it.
find_package(TBB REQUIRED)
find_package(nlohmann_json REQUIRED)
vantage_library(training
  store.cpp
  train.cpp
)
target_link_libraries(vantage_training PUBLIC vantage::precompute vantage::perception
                      nlohmann_json::nlohmann_json
                      PRIVATE TBB::tbb $<BUILD_INTERFACE:vantage_warnings>)
if(SKBUILD)
  # pip install .: only the Python module is wanted, and it does not train.
  set_target_properties(vantage_training PROPERTIES EXCLUDE_FROM_ALL ON)
endif()
