# The Python module: vantage/_vantage (nanobind) beside the pure-Python package vantage/. Built by
# the main build when nanobind is found (scripts/install-deps.sh puts it in .venv) and by
# `pip install .` (scikit-build-core, pyproject.toml at the repository root).
find_package(nanobind CONFIG REQUIRED)
nanobind_add_module(_vantage NB_STATIC src/vantage_py.cpp)
# Never tools/ (the command line): the semantics and config readers are vantage::config's, the
# robot profiles the runtime's (checked below and by the layering test).
target_link_libraries(_vantage PRIVATE vantage::runtime vantage::perception vantage::precompute
                      vantage::config)
_vantage_forbid(_vantage "^vantage$" "^vantage_cli" "^CLI11")
# In the build tree the package is build/python/vantage: the pure files are copied beside the
# module, so PYTHONPATH=build/python imports what was just built.
set(pkg "${CMAKE_CURRENT_BINARY_DIR}/vantage")
set_target_properties(_vantage PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${pkg}")
configure_file(vantage/__init__.py "${pkg}/__init__.py" COPYONLY)
install(TARGETS _vantage LIBRARY DESTINATION vantage COMPONENT python)
install(FILES vantage/__init__.py DESTINATION vantage COMPONENT python)

if(VANTAGE_BUILD_TESTS)
  # pytest against the module just built (build/python), on the default world's bake.
  add_test(NAME python_bindings
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_bindings PROPERTIES FIXTURES_REQUIRED office TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};VANTAGE_BINARY=$<TARGET_FILE:vantage>;VANTAGE_TEST_OFFICE=${PROJECT_BINARY_DIR}/tests/office;VANTAGE_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg")
  # The packaging works: `pip wheel` of the repository (scikit-build-core, a build of its own, at
  # -O0 in build/pip-test: it checks the packaging, not the speed, and -O0 compiles in half the time;
  # as a unity build, which took 167 s against 220 s on 2 cores), installed into a fresh virtual
  # environment, imported there and compared with the build's.
  add_test(NAME python_pip_install
    COMMAND sh -c "set -e; d=$(mktemp -d); CMAKE_BUILD_PARALLEL_LEVEL=$(nproc) '${Python_EXECUTABLE}' -m pip wheel -q --no-build-isolation --no-deps --config-settings=build-dir='${PROJECT_BINARY_DIR}/pip-test' --config-settings=cmake.build-type=Debug --config-settings=cmake.define.CMAKE_CXX_FLAGS_DEBUG=-O0 --config-settings=cmake.define.CMAKE_UNITY_BUILD=ON -w $d/wheel '${PROJECT_SOURCE_DIR}' > $d/pip.log 2>&1 || { tail -40 $d/pip.log; exit 1; }; /usr/bin/python3 -m venv --system-site-packages $d/env; $d/env/bin/pip install -q --no-deps $d/wheel/*.whl; cd $d; $d/env/bin/python '${CMAKE_CURRENT_SOURCE_DIR}/tests/smoke.py' '${PROJECT_BINARY_DIR}/tests/office/office_bundle' '$<TARGET_FILE:vantage>'; rm -rf $d")
  set_tests_properties(python_pip_install PROPERTIES FIXTURES_REQUIRED office TIMEOUT 1800)
endif()
