# Benchmarks: bench_map.py drives the vantage binary; bench_bake is a binary so that every backend
# and its baselines run in one process on the same rays.
add_executable(bench_bake bench_bake.cpp)
target_link_libraries(bench_bake PRIVATE vantage_cli_config vantage::precompute vantage_warnings)
target_include_directories(bench_bake PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_compile_definitions(bench_bake PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The runtime benchmark links the runtime only, as a robot-side program would.
add_executable(bench_runtime bench_runtime.cpp)
target_link_libraries(bench_runtime PRIVATE vantage::runtime vantage_warnings)
