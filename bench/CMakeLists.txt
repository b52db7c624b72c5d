# Benchmarks: bench_map.py drives the vantage binary; bench_bake is a binary so that every backend
# and its baselines run in one process on the same rays.
add_executable(bench_bake bench_bake.cpp)
target_link_libraries(bench_bake PRIVATE vantage::config vantage::precompute vantage_warnings)
target_include_directories(bench_bake PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_compile_definitions(bench_bake PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The runtime benchmark links the runtime only, as a robot-side program would.
add_executable(bench_runtime bench_runtime.cpp)
target_link_libraries(bench_runtime PRIVATE vantage::runtime vantage_warnings)

# The standalone GPU check (bench/gpu_check builds it alone with CMake and nvcc); here it is built
# with the project so that CI compiles and links it.
if(VANTAGE_WITH_CUDA)
  add_executable(gpu_check gpu_check/gpu_check.cpp)
  target_link_libraries(gpu_check PRIVATE vantage::densebake vantage_warnings)
endif()
if(VANTAGE_WITH_CUDA AND VANTAGE_BUILD_TESTS)
  # Where no GPU is, the check still runs its CPU path on a fresh export (the GPU path needs one).
  add_test(NAME gpu_check_cpu_path
    COMMAND sh -c "set -e; d=$(mktemp -d); \"$<TARGET_FILE:vantage>\" map \"${PROJECT_SOURCE_DIR}/tests/data/room.yaml\" -o $d/room.bt -q; \"$<TARGET_FILE:vantage>\" bake $d/room.bt --semantics \"${PROJECT_SOURCE_DIR}/maps/semantics.yaml\" -o $d/b -q --export-grid $d/g > /dev/null; \"$<TARGET_FILE:gpu_check>\" $d/g --cpu-only --runs 1; rm -rf $d")
endif()

# The scaling study's plot (bench_scaling.py drives vantage and calls it).
add_executable(plot_scaling plot_scaling.cpp)
target_link_libraries(plot_scaling PRIVATE vantage::precompute vantage_warnings)

if(VANTAGE_BUILD_TESTS)
  # bench_bake's bundles are real bundles: vantage info checks them and vantage plan runs on one
  # (with --map, the bundle must name the map bench_bake baked).
  add_test(NAME bench_bake_bundle_is_readable
    COMMAND sh -c "set -e; d=$(mktemp -d); \"$<TARGET_FILE:bench_bake>\" --runs 1 --keep $d \"${PROJECT_SOURCE_DIR}/tests/data/room.yaml\" > $d/bench.md 2> $d/bench.log || { cat $d/bench.log; exit 1; }; \"$<TARGET_FILE:vantage>\" info $d/room_bundle; \"$<TARGET_FILE:vantage>\" plan $d/room_bundle --pose 2.5,1.5,0 --map $d/room.bt; rm -rf $d")
endif()

if(VANTAGE_WITH_PCL)
# The depth camera and observe(): the noise check, render and observe speed against the bake's
# Embree rates and PCL's VoxelGrid, and observe() against V (bench_sensor.cpp says what it prints).
find_package(PCL 1.10 REQUIRED COMPONENTS common filters)
find_package(TBB REQUIRED)
add_executable(bench_sensor bench_sensor.cpp)
target_link_libraries(bench_sensor PRIVATE vantage::config vantage::perception vantage::precompute
                      TBB::tbb ${PCL_LIBRARIES} vantage_warnings)
target_include_directories(bench_sensor PRIVATE ${PROJECT_SOURCE_DIR}/tests ${OCTOMAP_INCLUDE_DIRS})
target_include_directories(bench_sensor SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(bench_sensor PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# observe() on the real Kinect frames of ../shared/data/pcd_tabletop (eval_real_clouds.cpp).
find_package(PCL 1.10 REQUIRED COMPONENTS common io sample_consensus segmentation)
add_executable(eval_real_clouds eval_real_clouds.cpp)
target_link_libraries(eval_real_clouds PRIVATE vantage::perception ${PCL_LIBRARIES} vantage_warnings)
target_include_directories(eval_real_clouds SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})

# Tabletop segmentation against the labelled mOSD frames (eval_segmentation.cpp).
add_executable(eval_segmentation eval_segmentation.cpp)
target_link_libraries(eval_segmentation PRIVATE vantage::perception ${PCL_LIBRARIES} vantage_warnings)
target_include_directories(eval_segmentation SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
endif()

if(VANTAGE_WITH_PCL)
# Recognition speed on one core against PCL's tutorial pipeline, and the K-NN index against brute
# force (bench_recognition.cpp says what it prints).
find_package(PCL 1.10 REQUIRED COMPONENTS common features search kdtree)
add_executable(bench_recognition bench_recognition.cpp)
target_link_libraries(bench_recognition PRIVATE vantage::training TBB::tbb ${PCL_LIBRARIES}
                      vantage_warnings)
target_include_directories(bench_recognition SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(bench_recognition PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
