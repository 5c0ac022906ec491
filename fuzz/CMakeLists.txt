# libFuzzer targets, one per input parser (maps, scenarios, scenes, parameters, bench requests,
# the map frame) plus one that plans on fuzzed maps (SACO_FUZZ=ON).
# Use the `fuzz` preset: it builds the whole project with clang and
# -fsanitize=fuzzer-no-link,address,undefined, so the saco libraries are instrumented too;
# the targets here add -fsanitize=fuzzer (libFuzzer's main). scripts/fuzz.sh builds and runs them.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SACO_FUZZ=ON needs clang (libFuzzer): use `cmake --preset fuzz`")
endif()
if(NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
  message(WARNING "SACO_FUZZ=ON without -fsanitize=fuzzer-no-link in CMAKE_CXX_FLAGS: the "
                  "libraries are not instrumented, coverage guidance only sees the targets. "
                  "Use `cmake --preset fuzz`.")
endif()

set(SACO_FUZZ_TARGETS matrix movingai_map scen ros_yaml pgm png scene params plan bench_request
    frame http plan_request)
foreach(t ${SACO_FUZZ_TARGETS})
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE saco::io)
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  saco_set_warnings(fuzz_${t})
endforeach()
target_link_libraries(fuzz_http PRIVATE saco_http_parser)
# The bench request target serves the bundled maps to its stub loader (read-only, by file name).
target_compile_definitions(fuzz_bench_request PRIVATE SACO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_custom_target(saco_fuzz_all)
foreach(t ${SACO_FUZZ_TARGETS})
  add_dependencies(saco_fuzz_all fuzz_${t})
endforeach()
