# The Python package saco: the extension saco._saco (pybind11, over saco::io) and the package's
# files, laid out in <build>/python/saco as they are installed, so PYTHONPATH=<build>/python
# imports the build tree. scripts/install-python.sh installs it (component python).
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  find_package(Python3 3.8 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
  find_package(pybind11 2.6 CONFIG REQUIRED)
endif()

set(SACO_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR})
set(SACO_PYTHON_PACKAGE_DIR ${SACO_PYTHON_DIR}/saco)

# One source a concern (src/bindings.hpp lists them); each file's helpers stay in its own
# unnamed namespace, the shared ones are declared once in convert.hpp and map.hpp.
pybind11_add_module(saco_python MODULE src/module.cpp src/errors.cpp src/convert.cpp src/map.cpp
                    src/plan.cpp src/bench.cpp)
# A static io layer carries yaml-cpp's archive for the CLI, and Debian's is not position
# independent: the shared yaml-cpp, right after the io layer and ahead of that archive, resolves
# the symbols first (as in the server module), so the archive adds nothing.
target_link_libraries(saco_python PRIVATE saco::io saco_layer_io ${SACO_YAML_CPP_TARGET})
set_target_properties(saco_python PROPERTIES OUTPUT_NAME _saco
                                             LIBRARY_OUTPUT_DIRECTORY ${SACO_PYTHON_PACKAGE_DIR})
saco_set_warnings(saco_python)
# pybind11 links with -flto: let GCC's link-time step use the machine's cores (plain -flto runs
# it serially, with a warning).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_link_options(saco_python PRIVATE -flto=auto)
endif()
# saco::io loads the picture module from beside the library holding it (here the extension):
# the build tree gets the layout of an installed package.
add_custom_command(TARGET saco_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different $<TARGET_FILE:saco_plot> ${SACO_PYTHON_PACKAGE_DIR}/
  VERBATIM)

# The pure-Python files, their type stubs and the typed-package marker, copied at configure
# time (an edit re-runs CMake).
file(GLOB SACO_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/saco/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/saco/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/saco/py.typed)
foreach(src ${SACO_PYTHON_SOURCES})
  get_filename_component(n ${src} NAME)
  configure_file(${src} ${SACO_PYTHON_PACKAGE_DIR}/${n} COPYONLY)
endforeach()

# `cmake --install <build> --component python --prefix SITE` puts the package folder saco/ into
# SITE (a site-packages or dist-packages folder; install-python.sh does so). A build configured
# with SACO_PYTHON_INSTALL_DIR=SITE installs there without --prefix.
set(SACO_PYTHON_INSTALL_DIR "" CACHE PATH
    "Folder the package saco is installed into (a site-packages or dist-packages folder)")
if(SACO_PYTHON_INSTALL_DIR)
  set(_saco_python_destination ${SACO_PYTHON_INSTALL_DIR}/saco)
else()
  set(_saco_python_destination saco)
endif()
install(TARGETS saco_python saco_plot
        LIBRARY DESTINATION ${_saco_python_destination} COMPONENT python EXCLUDE_FROM_ALL)
install(FILES ${SACO_PYTHON_SOURCES} DESTINATION ${_saco_python_destination}
        COMPONENT python EXCLUDE_FROM_ALL)

# The tests need pytest, the example matplotlib (Debian python3-pytest, python3-matplotlib).
set(SACO_PYTHON_TESTS OFF)
if(SACO_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, matplotlib"
                  RESULT_VARIABLE _saco_pytest_missing OUTPUT_QUIET ERROR_QUIET)
  if(_saco_pytest_missing)
    message(STATUS "pytest or matplotlib for ${Python3_EXECUTABLE} not found: Python tests not "
                   "registered (scripts/deps.sh installs them)")
  else()
    set(SACO_PYTHON_TESTS ON)
  endif()
endif()
if(SACO_PYTHON_TESTS)
  # pytest writes no cache into the source tree; the CLI the tests compare with is this build's.
  set(_saco_pytest_env
      PYTHONPATH=${SACO_PYTHON_DIR}
      SACO_EXPECT_PACKAGE_DIR=${SACO_PYTHON_PACKAGE_DIR}
      PYTHONDONTWRITEBYTECODE=1
      SACO_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      SACO_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/test_tmp
      MPLBACKEND=Agg)
  if(TARGET saco)
    list(APPEND _saco_pytest_env SACO_CLI=$<TARGET_FILE:saco>)
  endif()
  add_test(NAME python_pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  add_test(NAME python_example_compare_planners
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/compare_planners.py
                   --out ${CMAKE_CURRENT_BINARY_DIR}/compare_planners.png
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_pytest python_example_compare_planners PROPERTIES
                       LABELS python ENVIRONMENT "${_saco_pytest_env}" TIMEOUT 300)
endif()

# The package installed as a Python user installs it (python/tests_install, label
# python-install): pip into a virtual environment made with --system-site-packages, and
# scripts/install-python.sh, each followed by python/tests against that copy. They reuse this
# build's module (SACO_PYTHON_BUILD_DIR), so they cost no compilation: about a minute, in the
# default run. -DSACO_TEST_PIP_BUILD=ON adds python_pip_build, where pip's backend runs its own
# CMake build of the module (a full build of the library: minutes).
option(SACO_TEST_PIP_BUILD "Python install tests: also let pip build the module from scratch" OFF)
set(SACO_PYTHON_INSTALL_TESTS OFF)
if(SACO_PYTHON_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import venv, ensurepip, setuptools, wheel"
                  RESULT_VARIABLE _saco_venv_missing OUTPUT_QUIET ERROR_QUIET)
  if(_saco_venv_missing)
    message(STATUS "venv, ensurepip, setuptools or wheel for ${Python3_EXECUTABLE} not found: "
                   "Python install tests not registered (scripts/deps.sh installs them)")
  else()
    set(SACO_PYTHON_INSTALL_TESTS ON)
  endif()
endif()
if(SACO_PYTHON_INSTALL_TESTS)
  set(_saco_install_env
      PYTHONDONTWRITEBYTECODE=1
      SACO_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      SACO_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/install_test_tmp)
  if(TARGET saco)
    list(APPEND _saco_install_env SACO_CLI=$<TARGET_FILE:saco>)
  endif()
  add_test(NAME python_install
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests_install
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_install PROPERTIES
                       LABELS "python;python-install" TIMEOUT 900
                       ENVIRONMENT "${_saco_install_env};SACO_BUILD_DIR=${PROJECT_BINARY_DIR}")
  if(SACO_TEST_PIP_BUILD)
    add_test(NAME python_pip_build
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/tests_install -k pip
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python_pip_build PROPERTIES
                         LABELS "python;python-install;python-pip-build" TIMEOUT 3600
                         ENVIRONMENT "${_saco_install_env}")
  endif()
endif()
