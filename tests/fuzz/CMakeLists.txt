# Fuzz targets, one per loader (README.md here). Each fuzz_NAME.cpp defines
# LLVMFuzzerTestOneInput; in every build it is linked with replay_main.cpp as fuzz_replay_NAME,
# and the test fuzz_replay_NAME runs it over corpus/NAME and regressions/NAME. With
# VANTAGE_SANITIZE (clang) each is also linked with libFuzzer's main as fuzz_NAME
# (scripts/sanitize.sh runs them).
find_package(nlohmann_json REQUIRED)

set(VANTAGE_FUZZ_TARGETS "" CACHE INTERNAL "")
function(add_vantage_fuzz name)
  cmake_parse_arguments(F "" "" "LIBS;DEFINITIONS" ${ARGN})
  add_library(fuzz_target_${name} OBJECT fuzz_${name}.cpp)
  target_link_libraries(fuzz_target_${name} PUBLIC ${F_LIBS} PRIVATE vantage_warnings)
  target_include_directories(fuzz_target_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(fuzz_target_${name} PRIVATE ${F_DEFINITIONS})

  add_executable(fuzz_replay_${name} replay_main.cpp $<TARGET_OBJECTS:fuzz_target_${name}>)
  target_link_libraries(fuzz_replay_${name} PRIVATE ${F_LIBS} vantage_warnings)
  add_test(NAME fuzz_replay_${name}
           COMMAND fuzz_replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                   ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS fuzz TIMEOUT 600)
  if(VANTAGE_SANITIZE)
    set_tests_properties(fuzz_replay_${name} PROPERTIES ENVIRONMENT
      "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
  endif()

  if(VANTAGE_SANITIZE)
    add_executable(fuzz_${name} $<TARGET_OBJECTS:fuzz_target_${name}>)
    target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endif()
  set(VANTAGE_FUZZ_TARGETS ${VANTAGE_FUZZ_TARGETS} ${name} CACHE INTERNAL "")
endfunction()

add_vantage_fuzz(npy LIBS vantage::core)
add_vantage_fuzz(mapped_npy LIBS vantage::core)
add_vantage_fuzz(bundle_manifest LIBS vantage::core)
add_vantage_fuzz(map_server LIBS vantage::core)
add_vantage_fuzz(depth_png LIBS vantage::core)
add_vantage_fuzz(bundle LIBS vantage::runtime
  DEFINITIONS VANTAGE_FUZZ_SEED_BUNDLE="${CMAKE_CURRENT_SOURCE_DIR}/seed_bundle")
add_vantage_fuzz(world_yaml LIBS vantage::precompute)
add_vantage_fuzz(sdf_world LIBS vantage::precompute)
add_vantage_fuzz(octomap LIBS vantage::precompute)
add_vantage_fuzz(mesh LIBS vantage::precompute)
add_vantage_fuzz(semantics LIBS vantage::config)
add_vantage_fuzz(robot_profile LIBS vantage::config)
add_vantage_fuzz(explored_mask LIBS vantage::config nlohmann_json::nlohmann_json
  DEFINITIONS VANTAGE_FUZZ_SEED_BUNDLE="${CMAKE_CURRENT_SOURCE_DIR}/seed_bundle")
if(VANTAGE_WITH_PCL)
  add_vantage_fuzz(pcd LIBS vantage::perception)
  add_vantage_fuzz(model_store LIBS vantage::perception nlohmann_json::nlohmann_json)
endif()

# The names, for scripts/sanitize.sh: build-sanitize/tests/fuzz/targets.txt.
string(REPLACE ";" "\n" _fuzz_names "${VANTAGE_FUZZ_TARGETS}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/targets.txt "${_fuzz_names}\n")
