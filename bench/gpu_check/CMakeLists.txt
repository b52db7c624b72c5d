# The standalone GPU check: the dense pipeline and its CUDA executor from the source tree, with
# nothing but CMake, nvcc and a C++ compiler (no Debian packages):
#   cmake -S bench/gpu_check -B build-gpu && cmake --build build-gpu -j
#   build-gpu/gpu_check EXPORT_DIR --cpu
cmake_minimum_required(VERSION 3.22)
project(vantage_gpu_check LANGUAGES CXX CUDA)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CUDA_STANDARD 17)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
  set(CMAKE_CUDA_ARCHITECTURES 80 90)
endif()
find_package(CUDAToolkit REQUIRED)
find_package(Threads REQUIRED)
set(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)
add_executable(gpu_check gpu_check.cpp ${ROOT}/densebake/problem.cpp ${ROOT}/densebake/problem_io.cpp
               ${ROOT}/densebake/lockstep_walk.cpp ${ROOT}/densebake/pair_frusta.cpp ${ROOT}/densebake/free_space.cpp
               ${ROOT}/densebake/cuda/executor.cu ${ROOT}/core/npy.cpp ${ROOT}/core/atomic_write.cpp)
target_include_directories(gpu_check PRIVATE ${ROOT}/kernels ${ROOT}/core ${ROOT}/densebake)
target_compile_definitions(gpu_check PRIVATE VANTAGE_HAVE_CUDA=1)
target_compile_options(gpu_check PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--fmad=false>)
target_link_libraries(gpu_check PRIVATE CUDA::cudart_static Threads::Threads)
# As in densebake/CMakeLists.txt: the lock-step walk and the batched frustum test round as the
# scalar code.
set_source_files_properties(${ROOT}/densebake/lockstep_walk.cpp ${ROOT}/densebake/pair_frusta.cpp ${ROOT}/densebake/free_space.cpp
                            PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
