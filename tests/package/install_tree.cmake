# Installs a saco build tree into an empty prefix, for the package tests (CMakeLists.txt here).
#   cmake -DBUILD_DIR=... -DPREFIX=... -DCONFIG=... -P install_tree.cmake
# With -DSOURCE_DIR=... (and GENERATOR, CXX_COMPILER) it first configures and builds BUILD_DIR as
# a shared-library build of the library and the saco tool (no tests, no benchmarks).
foreach(v BUILD_DIR PREFIX CONFIG)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "install_tree.cmake: ${v} is not set")
  endif()
endforeach()

function(run)
  string(REPLACE ";" " " text "${ARGN}")
  message(STATUS "${text}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${text}")
  endif()
endfunction()

if(DEFINED SOURCE_DIR)
  run(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${BUILD_DIR} -G ${GENERATOR}
      -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_BUILD_TYPE=${CONFIG}
      -DCMAKE_INSTALL_PREFIX=${PREFIX} -DBUILD_SHARED_LIBS=ON
      -DSACO_BUILD_APP=ON -DSACO_BUILD_TESTS=OFF -DSACO_BUILD_BENCH=OFF -DSACO_FUZZ=OFF)
  cmake_host_system_information(RESULT jobs QUERY NUMBER_OF_LOGICAL_CORES)
  run(${CMAKE_COMMAND} --build ${BUILD_DIR} --config ${CONFIG} --parallel ${jobs})
endif()

# An empty prefix, so that a file the build no longer installs cannot make a test pass.
file(REMOVE_RECURSE ${PREFIX})
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX} --config ${CONFIG})
