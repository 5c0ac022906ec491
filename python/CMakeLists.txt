# The Python package saco: the extension saco._saco (pybind11, over saco::io) and the package's
# files, laid out in <build>/python/saco as they are installed, so PYTHONPATH=<build>/python
# imports the build tree. scripts/install-python.sh installs it (component python).
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  find_package(Python3 3.8 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
  find_package(pybind11 2.6 CONFIG REQUIRED)
endif()

set(SACO_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR})
set(SACO_PYTHON_PACKAGE_DIR ${SACO_PYTHON_DIR}/saco)

pybind11_add_module(saco_python MODULE src/module.cpp)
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

# The pure-Python files, copied at configure time (an edit re-runs CMake).
file(GLOB SACO_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/saco/*.py)
foreach(src ${SACO_PYTHON_SOURCES})
  get_filename_component(n ${src} NAME)
  configure_file(${src} ${SACO_PYTHON_PACKAGE_DIR}/${n} COPYONLY)
endforeach()

# Where `cmake --install <build> --component python` puts the package (install-python.sh sets it).
set(SACO_PYTHON_INSTALL_DIR "" CACHE PATH
    "Folder the package saco is installed into (a site-packages or dist-packages folder)")
if(SACO_PYTHON_INSTALL_DIR)
  install(TARGETS saco_python saco_plot
          LIBRARY DESTINATION ${SACO_PYTHON_INSTALL_DIR}/saco COMPONENT python EXCLUDE_FROM_ALL)
  install(FILES ${SACO_PYTHON_SOURCES} DESTINATION ${SACO_PYTHON_INSTALL_DIR}/saco
          COMPONENT python EXCLUDE_FROM_ALL)
endif()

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
