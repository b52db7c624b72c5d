# The layering of vantage's libraries, checked at configure time (DESIGN.md "Folders").
#   kernels     nothing
#   core        kernels (Eigen, SuiteSparse, OpenSSL, PNG, yaml-cpp)
#   densebake   kernels, core
#   runtime     core (+ kernels); never Embree, OctoMap, CUDA or precompute
#   perception  runtime, core (+ kernels), PCL; never Embree, OctoMap, CUDA or precompute
#   precompute  core, kernels, densebake, OctoMap, Embree, TBB, assimp
#   config      precompute, runtime (+ core, kernels, densebake), yaml-cpp; never perception, PCL,
#               CLI11 or tools/ (the command line)
#   training    precompute, perception (+ runtime, core, kernels, densebake), TBB; never config,
#               CLI11 or tools/
#   sim         training, precompute, perception, runtime (+ core, kernels, densebake), TBB; never
#               config, CLI11 or tools/
#   python      the libraries (config, precompute, runtime, perception); never tools/ or CLI11
#               (checked in python/CMakeLists.txt, where the module is defined)
# Includes are checked by the `layering` test (cmake/check_includes.cmake).

# vantage_library(NAME [INTERFACE] SOURCES...): the library vantage_NAME, exported as
# vantage::NAME, whose public headers are the current folder's vantage/ tree (installed too).
function(vantage_library name)
  if(ARGV1 STREQUAL "INTERFACE")
    add_library(vantage_${name} INTERFACE)
    set(scope INTERFACE)
  else()
    add_library(vantage_${name} STATIC ${ARGN})
    set_target_properties(vantage_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    set(scope PUBLIC)
  endif()
  add_library(vantage::${name} ALIAS vantage_${name})
  set_target_properties(vantage_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(vantage_${name} ${scope}
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(vantage_${name} ${scope} cxx_std_20)
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/vantage DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          FILES_MATCHING PATTERN "*.h")
endfunction()

# Every library a target links, directly or through other targets of this project.
function(_vantage_link_closure target out)
  set(seen "")
  set(queue ${target})
  while(queue)
    list(POP_FRONT queue t)
    if(t IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${t})
    if(TARGET ${t})
      get_target_property(aliased ${t} ALIASED_TARGET)
      if(aliased)
        list(APPEND queue ${aliased})
        continue()
      endif()
      get_target_property(type ${t} TYPE)
      set(props INTERFACE_LINK_LIBRARIES)
      if(NOT type STREQUAL "INTERFACE_LIBRARY")
        list(APPEND props LINK_LIBRARIES)
      endif()
      foreach(p ${props})
        get_target_property(libs ${t} ${p})
        if(libs)
          foreach(l ${libs})
            string(REGEX REPLACE "^\\$<BUILD_INTERFACE:(.*)>$" "\\1" l "${l}")
            string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" l "${l}")
            list(APPEND queue ${l})
          endforeach()
        endif()
      endforeach()
    endif()
  endwhile()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()

function(_vantage_forbid target)
  _vantage_link_closure(${target} closure)
  foreach(lib ${closure})
    foreach(bad ${ARGN})
      if(lib MATCHES "${bad}")
        message(FATAL_ERROR "vantage layering: ${target} links ${lib} (matches '${bad}'), which "
                            "its layer may not use; see cmake/VantageLayers.cmake")
      endif()
    endforeach()
  endforeach()
endfunction()

function(vantage_check_layers)
  set(heavy "^embree" "^octo" "^CUDA::" "cudart" "^assimp" "[Pp][Cc][Ll]")
  _vantage_forbid(vantage_kernels ${heavy} "^vantage_(core|densebake|runtime|precompute|config)$")
  _vantage_forbid(vantage_core ${heavy} "^vantage_(densebake|runtime|precompute|config)$" "^TBB")
  _vantage_forbid(vantage_runtime ${heavy} "^vantage_(densebake|precompute|config|training)$"
                  "^TBB")
  _vantage_forbid(vantage_densebake "^embree" "^octo" "^assimp"
                  "^vantage_(runtime|precompute|config)$")
  _vantage_forbid(vantage_perception "^embree" "^octo" "^CUDA::" "cudart" "^assimp"
                  "^vantage_(densebake|precompute|config|training)$")
  _vantage_forbid(vantage_precompute "^vantage_(runtime|perception|config|training)$")
  _vantage_forbid(vantage_config "[Pp][Cc][Ll]" "^CLI11" "^vantage$" "^vantage_cli"
                  "^vantage_(perception|training)$")
  _vantage_forbid(vantage_training "^CLI11" "^vantage$" "^vantage_cli" "^vantage_config$"
                  "^vantage_sim$")
  _vantage_forbid(vantage_sim "^CLI11" "^vantage$" "^vantage_cli" "^vantage_config$")
endfunction()
