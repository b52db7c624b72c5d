# A program built against the installed vantage package, as a user's project would build it:
# find_package(vantage), then the libraries by their exported names.
cmake_minimum_required(VERSION 3.22)
project(vantage_consumer LANGUAGES C CXX)
find_package(vantage 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE vantage::core vantage::runtime vantage::precompute)
# The README's C++ example (the runtime alone).
add_executable(next_view next_view.cpp)
target_link_libraries(next_view PRIVATE vantage::runtime)
# The perception with PCL (a package built with VANTAGE_WITH_PCL, the default).
if(VANTAGE_WITH_PCL)
  add_executable(tabletop tabletop.cpp)
  target_link_libraries(tabletop PRIVATE vantage::perception)
endif()
