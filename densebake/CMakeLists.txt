# The dense visibility pipeline (tiles, count/scan/fill passes) over the kernels, run on the CPU
# and, with VANTAGE_WITH_CUDA, on an NVIDIA GPU. Plain C++ and CUDA only: bench/gpu_check builds
# these same files with nothing but CMake and nvcc.
find_package(Threads REQUIRED)
if(VANTAGE_WITH_CUDA)
  set(VANTAGE_DENSEBAKE_CUDA cuda/executor.cu)
else()
  set(VANTAGE_DENSEBAKE_CUDA cuda_unavailable.cpp)
endif()
add_library(vantage_densebake STATIC problem.cpp ${VANTAGE_DENSEBAKE_CUDA})
add_library(vantage::densebake ALIAS vantage_densebake)
target_include_directories(vantage_densebake PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(vantage_densebake PUBLIC vantage::kernels PRIVATE Threads::Threads vantage_warnings)
set_target_properties(vantage_densebake PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The CPU executor runs on TBB here (the standalone GPU check uses a plain thread pool instead).
find_package(TBB REQUIRED)
target_link_libraries(vantage_densebake PRIVATE TBB::tbb)
target_compile_definitions(vantage_densebake PRIVATE VANTAGE_DENSEBAKE_TBB=1)
if(VANTAGE_WITH_CUDA)
  target_link_libraries(vantage_densebake PRIVATE CUDA::cudart_static)
  target_compile_definitions(vantage_densebake PUBLIC VANTAGE_HAVE_CUDA=1)
  # No fused multiply-add contraction: the GPU then rounds exactly as the CPU (x86-64 without
  # -march has no FMA), so cuda and cpu-dda give the same V bit for bit.
  target_compile_options(vantage_densebake PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--fmad=false>)
endif()

# Reading and writing a problem folder (vantage bake --export-grid): .npy through the runtime's
# reader and writer.
add_library(vantage_densebake_io STATIC problem_io.cpp)
target_link_libraries(vantage_densebake_io PUBLIC vantage::densebake PRIVATE vantage::runtime vantage_warnings)
