# The layering of vantage's libraries, checked at configure time (DESIGN.md "Folders").
#   kernels     nothing
#   core        nothing of the project (Eigen, SuiteSparse, OpenSSL, PNG, yaml-cpp)
#   densebake   kernels, core
#   runtime     core (+ kernels); never Embree, OctoMap, CUDA or precompute
#   precompute  core, kernels, densebake, OctoMap, Embree, TBB, assimp
# Includes are checked by the `layering` test (cmake/check_includes.cmake).

# Installs the public headers of the current folder's library (its vantage/ tree).
function(vantage_install_headers dir)
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${dir} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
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
  _vantage_forbid(vantage_kernels ${heavy} "^vantage_(core|densebake|runtime|precompute)$")
  _vantage_forbid(vantage_core ${heavy} "^vantage_(densebake|runtime|precompute)$" "^TBB")
  _vantage_forbid(vantage_runtime ${heavy} "^vantage_(densebake|precompute)$" "^TBB")
  _vantage_forbid(vantage_densebake "^embree" "^octo" "^assimp" "^vantage_(runtime|precompute)$")
  _vantage_forbid(vantage_precompute "^vantage_runtime$")
endfunction()
