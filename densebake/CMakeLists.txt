# vantage::densebake — the dense visibility pipeline (tiles, count/scan/fill passes) over the
# kernels, run on the CPU and, with VANTAGE_WITH_CUDA, on an NVIDIA GPU: the engine of the bake's
# cpu-dda and cuda backends. Plain C++ and CUDA over kernels/ and core's headers only:
# bench/gpu_check builds these same files with nothing but CMake and nvcc.
find_package(Threads REQUIRED)
find_package(TBB REQUIRED)
if(VANTAGE_WITH_CUDA)
  set(VANTAGE_DENSEBAKE_CUDA cuda/executor.cu)
else()
  set(VANTAGE_DENSEBAKE_CUDA cuda_unavailable.cpp)
endif()
vantage_library(densebake problem.cpp problem_io.cpp lockstep_walk.cpp pair_frusta.cpp free_space.cpp
                ${VANTAGE_DENSEBAKE_CUDA})
target_link_libraries(vantage_densebake PUBLIC vantage::kernels vantage::core
                      PRIVATE Threads::Threads TBB::tbb $<BUILD_INTERFACE:vantage_warnings>)
# The lock-step walk and the batched frustum test repeat the scalar code's arithmetic lane by
# lane: no a · b + c fused into one rounding (AVX-512 brings FMA with it), so that their V is the
# scalar code's bit for bit. (Files with their own options stay out of unity batches.)
set_source_files_properties(lockstep_walk.cpp pair_frusta.cpp PROPERTIES COMPILE_OPTIONS
                                                                         -ffp-contract=off)
# The CPU executor runs on TBB here (the standalone GPU check uses a plain thread pool instead).
target_compile_definitions(vantage_densebake PRIVATE VANTAGE_DENSEBAKE_TBB=1)
if(VANTAGE_WITH_CUDA)
  target_link_libraries(vantage_densebake PRIVATE CUDA::cudart_static)
  target_compile_definitions(vantage_densebake PUBLIC VANTAGE_HAVE_CUDA=1)
  # No fused multiply-add contraction: the GPU then rounds exactly as the CPU (x86-64 without
  # -march has no FMA), so cuda and cpu-dda give the same V bit for bit.
  target_compile_options(vantage_densebake PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--fmad=false>)
endif()
