find_package(GTest REQUIRED)
include(GoogleTest)

set(SACO_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# Shared test helpers (random maps, data paths).
add_library(saco_test_support STATIC support/test_support.cpp support/colony_replay.cpp)
target_include_directories(saco_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(saco_test_support PUBLIC saco::io GTest::gtest)
saco_set_warnings(saco_test_support)
target_compile_definitions(saco_test_support PUBLIC
  SACO_TEST_DATA_DIR="${SACO_TEST_DATA_DIR}"
  SACO_MAPS_DIR="${PROJECT_SOURCE_DIR}/data/maps"
  SACO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SACO_BINARY_DIR="${PROJECT_BINARY_DIR}")

# saco_test(<label> <name> sources...): one executable per test file, discovered per case.
function(saco_test label name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE saco_test_support GTest::gtest_main)
  saco_set_warnings(${name})
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB SACO_UNIT_TESTS CONFIGURE_DEPENDS unit/*_test.cpp)
foreach(src ${SACO_UNIT_TESTS})
  get_filename_component(n ${src} NAME_WE)
  saco_test(unit ${n} ${src})
endforeach()
# The memory-estimate and image-table tests write PNG bytes with zlib (libpng's own dependency).
target_link_libraries(memory_estimate_test PRIVATE PNG::PNG)
target_link_libraries(image_table_test PRIVATE PNG::PNG)
# saco serve's HTTP request parser (src/serve/http_parser.cpp).
target_link_libraries(http_parser_test PRIVATE saco_http_parser)
# The private search primitives (src/search; the colony's pool, src/planners/aco; the jump
# searches' open list, src/planners);
# inflation_test: inflate()'s two methods.
foreach(t bucket_queue_test far_apart_test inflation_test aco_worker_pool_test
    jump_open_list_test padded_grid_test jps_sparse_test)
  target_link_libraries(${t} PRIVATE saco_layer_search)
endforeach()
foreach(kind contract golden property realmap)
  file(GLOB srcs CONFIGURE_DEPENDS ${kind}/*_test.cpp)
  foreach(src ${srcs})
    get_filename_component(n ${src} NAME_WE)
    saco_test(${kind} ${kind}_${n} ${src})
  endforeach()
endforeach()
# prune's walk between centres (src/smoothing/centre_walk.hpp, private; src/ comes with the search
# layer).
target_link_libraries(property_prune_oracle_test PRIVATE saco_layer_search)

if(SACO_BUILD_APP)
  file(GLOB SACO_CLI_TESTS CONFIGURE_DEPENDS cli/*_test.cpp)
  foreach(src ${SACO_CLI_TESTS})
    get_filename_component(n ${src} NAME_WE)
    # resource_test: saco under setrlimit (memory, file size); label resource, in the default run.
    set(label cli)
    if(n STREQUAL "resource_test")
      set(label resource)
    endif()
    saco_test(${label} cli_${n} ${src})
    target_compile_definitions(cli_${n} PRIVATE SACO_EXE="$<TARGET_FILE:saco>")
    add_dependencies(cli_${n} saco)
  endforeach()
  # The nav_msgs/Path YAML that --path-out writes is read back with a YAML parser.
  target_link_libraries(cli_frame_cli_test PRIVATE ${SACO_YAML_CPP_LINK})
  target_include_directories(cli_frame_cli_test SYSTEM PRIVATE
    $<TARGET_PROPERTY:${SACO_YAML_CPP_TARGET},INTERFACE_INCLUDE_DIRECTORIES>)

  # The viewer of `saco serve` in a real browser (tests/browser, docs/viewer.md).
  find_program(SACO_NODE node)
  find_program(SACO_CHROMIUM NAMES chromium chromium-browser)
  if(SACO_NODE AND SACO_CHROMIUM)
    add_test(NAME browser_viewer COMMAND ${SACO_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/run.mjs)
    set_tests_properties(browser_viewer PROPERTIES LABELS browser TIMEOUT 600 SKIP_RETURN_CODE 77
      ENVIRONMENT "SACO=$<TARGET_FILE:saco>;CHROMIUM=${SACO_CHROMIUM}")
  else()
    message(STATUS "saco: node or chromium not found, browser tests not added "
                   "(scripts/browser-test-deps.sh installs them)")
  endif()
endif()

# saco serve end to end (label serve): the server as a child process, cpp-httplib's client.
if(SACO_BUILD_APP AND TARGET saco_serve AND httplib_FOUND)
  saco_test(serve serve_test serve/serve_test.cpp)
  target_compile_definitions(serve_test PRIVATE SACO_EXE="$<TARGET_FILE:saco>")
  target_link_libraries(serve_test PRIVATE PkgConfig::httplib)
  add_dependencies(serve_test saco saco_serve)
endif()

# The claims presets are what scripts/make_claims_presets.py makes from the fair maps' manifest.
add_test(NAME claims_presets_up_to_date
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/make_claims_presets.py --check)
set_tests_properties(claims_presets_up_to_date PROPERTIES LABELS unit)

# docs/results.md's generator on small benches: the claims table says what the summaries say.
add_test(NAME results_page_claims
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/results/results_page_test.py
                 $<TARGET_FILE:saco> ${PROJECT_SOURCE_DIR})
set_tests_properties(results_page_claims PROPERTIES LABELS cli)

# The layers (the table in CMakeLists.txt): no include or layer link runs upward.
add_test(NAME layers_no_upward_includes
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check-layers.py ${PROJECT_SOURCE_DIR})
set_tests_properties(layers_no_upward_includes PROPERTIES LABELS unit)

add_subdirectory(package)
