# Package tests (label `package`): saco installed into a prefix in the build tree, and small
# consumer projects (consumer/) built against it with find_package(saco).
#   package_install, package_consumer_core, package_consumer: this build tree (static unless
#     BUILD_SHARED_LIBS); a user of saco::core alone configured where nothing but the saco
#     prefix can be found, and a user of the whole library.
#   package_shared_* (labels package, package-shared; only with -DSACO_TEST_SHARED=ON): a
#     shared-library build of these sources (build tree package-test/shared, a second full build
#     of the libraries and the tool: minutes the first time, then incremental), its consumers and
#     the installed saco tool.
option(SACO_TEST_SHARED "package tests: also build, install and use a shared-library build" OFF)
set(_consumer ${CMAKE_CURRENT_SOURCE_DIR}/consumer)
set(_ros_map ${PROJECT_SOURCE_DIR}/tests/data/ros/png.yaml)
set(_root ${PROJECT_BINARY_DIR}/package-test)

# saco_consumer_test(NAME PREFIX FIXTURE [CONSUMER OPTIONS...] [RUN command args...])
function(saco_consumer_test name prefix fixture)
  cmake_parse_arguments(PARSE_ARGV 3 arg "" "" "OPTIONS;RUN")
  add_test(NAME ${name}
    COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${_consumer} ${_root}/${name}
            --build-generator ${CMAKE_GENERATOR}
            --build-options -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=$<CONFIG>
                            -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} ${arg_OPTIONS}
            --test-command ${arg_RUN})
  set(labels package)
  if(fixture STREQUAL "saco_shared_installed")
    list(APPEND labels package-shared)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${labels}" FIXTURES_REQUIRED ${fixture})
endfunction()

# --- this build tree.
set(_prefix ${_root}/prefix)
add_test(NAME package_install
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${_prefix}
          -DCONFIG=$<CONFIG> -P ${CMAKE_CURRENT_SOURCE_DIR}/install_tree.cmake)
set_tests_properties(package_install PROPERTIES LABELS package FIXTURES_SETUP saco_installed)
# An installed saco serve finds the maps installed beside it, not the source tree's.
if(SACO_BUILD_APP)
  add_test(NAME package_installed_maps COMMAND ${_prefix}/bin/saco serve --help)
  set_tests_properties(package_installed_maps PROPERTIES LABELS package
    FIXTURES_REQUIRED saco_installed
    PASS_REGULAR_EXPRESSION "default: the bundled ${_prefix}/${CMAKE_INSTALL_DATADIR}/saco/maps")
endif()
saco_consumer_test(package_consumer_core ${_prefix} saco_installed
  OPTIONS -DSACO_CONSUMER_ISOLATED=ON -DSACO_CONSUMER_IO=OFF RUN consumer)
saco_consumer_test(package_consumer ${_prefix} saco_installed
  RUN consumer_io ${_ros_map} ${_root}/package_consumer)

# --- a shared-library build of the same sources, installed into its own prefix.
if(NOT SACO_TEST_SHARED)
  return()
endif()
set(_shared_build ${_root}/shared)
set(_shared_prefix ${_root}/shared-prefix)
add_test(NAME package_shared_install
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${_shared_build}
          -DPREFIX=${_shared_prefix} -DCONFIG=$<CONFIG> -DGENERATOR=${CMAKE_GENERATOR}
          -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/install_tree.cmake)
set_tests_properties(package_shared_install PROPERTIES
  LABELS "package;package-shared" FIXTURES_SETUP saco_shared_installed TIMEOUT 1800)
saco_consumer_test(package_shared_consumer_core ${_shared_prefix} saco_shared_installed
  OPTIONS -DSACO_CONSUMER_ISOLATED=ON -DSACO_CONSUMER_IO=OFF -DSACO_EXPECT_SHARED=ON
  RUN consumer)
# saco::io shared: only its public dependency (nlohmann_json) is needed to build against it;
# the picture module is found beside libsaco_io.so in the prefix.
saco_consumer_test(package_shared_consumer ${_shared_prefix} saco_shared_installed
  OPTIONS -DSACO_CONSUMER_ISOLATED=ON -DSACO_EXPECT_SHARED=ON
          -Dnlohmann_json_DIR=${nlohmann_json_DIR}
  RUN consumer_io ${_ros_map} ${_root}/package_shared_consumer
      ${_shared_prefix}/${CMAKE_INSTALL_LIBDIR})
# The installed tool, run from the prefix: the shared libraries and the picture module found.
add_test(NAME package_shared_cli
  COMMAND ${_shared_prefix}/${CMAKE_INSTALL_BINDIR}/saco plan
          ${PROJECT_SOURCE_DIR}/data/maps/classic/classic10.txt --planner astar
          --png ${_root}/package_shared_cli.png)
set_tests_properties(package_shared_cli PROPERTIES
  LABELS "package;package-shared" FIXTURES_REQUIRED saco_shared_installed)
