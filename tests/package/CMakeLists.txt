# Installs saco into the build tree and builds a small consumer with find_package(saco).
set(_prefix ${PROJECT_BINARY_DIR}/package-test/prefix)
set(_build ${PROJECT_BINARY_DIR}/package-test/consumer)
add_test(NAME package_install
  COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${_prefix} --config $<CONFIG>)
add_test(NAME package_consumer
  COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${_build}
          --build-generator ${CMAKE_GENERATOR}
          --build-options -DCMAKE_PREFIX_PATH=${_prefix} -DCMAKE_BUILD_TYPE=$<CONFIG>
          --test-command consumer)
set_tests_properties(package_install PROPERTIES LABELS package FIXTURES_SETUP saco_installed)
set_tests_properties(package_consumer PROPERTIES LABELS package FIXTURES_REQUIRED saco_installed)
