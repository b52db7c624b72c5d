# vantage::sim — the search simulator (paper §6): whole episodes of a SearchSession over a bundle
# with the ideal sensor (V's rows) or the rendered one (depth frames + observe), searches with
# recognition in the loop (objects placed on container cells, frames segmented and classified,
# stops judged against the truth), and their plots (paths over the potential map, bars). Above
# training (the test scenes' rules), precompute (the renderer) and perception; the command
# line's `vantage sim` and `vantage experiment` use it.
find_package(TBB REQUIRED)
vantage_library(sim
  evaluate.cpp
  find_search.cpp
  rendered_sensor.cpp
  sim.cpp
)
target_link_libraries(vantage_sim PUBLIC vantage::training vantage::precompute vantage::perception
                      vantage::runtime PRIVATE TBB::tbb $<BUILD_INTERFACE:vantage_warnings>)
if(SKBUILD)
  # pip install .: only the Python module is wanted, and it does not simulate.
  set_target_properties(vantage_sim PROPERTIES EXCLUDE_FROM_ALL ON)
endif()
