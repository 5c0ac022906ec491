cmake_minimum_required(VERSION 3.22)
project(saco VERSION 0.1.0 DESCRIPTION "Safe, smooth global path planning on grid maps"
        LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(SACO_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(SACO_TOP_LEVEL ON)
endif()

option(SACO_BUILD_APP "Build the saco command-line tool" ON)
option(SACO_BUILD_TESTS "Build the tests" ${SACO_TOP_LEVEL})
option(SACO_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ${SACO_TOP_LEVEL})
option(SACO_FUZZ "Build the libFuzzer targets (clang only)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(GNUInstallDirs)
include(cmake/SacoWarnings.cmake)

find_package(Threads REQUIRED)

# --- the layers. Layer table (scripts/check-layers.py reads it; the test
# layers_no_upward_includes fails on an include or a link of a layer target that runs against it):
# one layer a row, lowest first; each may use the layers it names and, in turn, theirs.
#
#   layer       folders                                   : uses
#   core        include/saco/core src/core                :
#   statistics  include/saco/statistics src/statistics    :
#   search      src/search                                : core
#   map         include/saco/map src/map                  : search
#   metrics     include/saco/metrics src/metrics          : map
#   smoothing   include/saco/smoothing src/smoothing      : metrics
#   planners    include/saco/planners src/planners        : smoothing
#   io          include/saco/io src/io                    : planners
#   generate    include/saco/generate src/generate        : io
#   setup       include/saco/setup src/setup              : io
#   experiment  include/saco/experiment src/experiment    : setup statistics
#   plot        src/plot                                  : io
#   serve       src/serve                                 : setup
#   top         apps python/src bench fuzz tests          : experiment plot serve generate
#
# Why this order: the grid, motion model, stop condition and cancellation (core) are what every
# step polls; the search primitives (bucket queue, bucket Dijkstra, padded grid, lazy array,
# open-list entry) serve the map's far-apart sampling and the planners, private (not installed);
# the metrics read the map's clearance field; smoothing measures with the metrics; a planner's
# report holds its metrics and smoothed path; io writes those reports and reads maps (inflated
# by the map layer); the generator of benchmark maps (fair maps) writes map and scene files and
# checks them as io reads them; setup assembles a plan request from them; the experiment runner runs
# requests and ranks them with statistics (standard library only). The picture and server
# modules are loaded at run time by io (plot_loader.cpp, viewer_server.cpp), never linked.
#
# One target per layer, saco_layer_<name> (libsaco_<name>; exported as saco::layer_<name>), linked
# only downward. Users link the two umbrellas: saco::core (core..planners) and saco::io
# (io..experiment, and saco::core).

# saco_layer(<name> SOURCES <globs>... [EXCLUDE <files>...] [PUBLIC|PRIVATE <targets>...])
function(saco_layer name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;EXCLUDE;PUBLIC;PRIVATE")
  file(GLOB sources CONFIGURE_DEPENDS ${arg_SOURCES})
  if(arg_EXCLUDE)
    list(REMOVE_ITEM sources ${arg_EXCLUDE})
  endif()
  set(t saco_layer_${name})
  add_library(${t} ${sources})
  target_include_directories(${t} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${t} PUBLIC cxx_std_20)
  target_link_libraries(${t} PUBLIC ${arg_PUBLIC} PRIVATE ${arg_PRIVATE})
  saco_set_warnings(${t})
  # Position independent in a static build too: the Python extension and the modules take the
  # archives. Shared (BUILD_SHARED_LIBS=ON): versioned; installed, they find each other beside
  # themselves. Symbols keep the default visibility.
  set_target_properties(${t} PROPERTIES OUTPUT_NAME saco_${name} EXPORT_NAME layer_${name}
    POSITION_INDEPENDENT_CODE ON VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  if(BUILD_SHARED_LIBS)
    set_target_properties(${t} PROPERTIES INSTALL_RPATH "$ORIGIN")
  endif()
endfunction()

saco_layer(core       SOURCES src/core/*.cpp       PUBLIC Threads::Threads)
saco_layer(statistics SOURCES src/statistics/*.cpp)
saco_layer(search     SOURCES src/search/*.cpp     PUBLIC saco_layer_core)
# Its headers are private: reached from src/ in the build tree, never installed.
target_include_directories(saco_layer_search PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)
saco_layer(map        SOURCES src/map/*.cpp        PUBLIC saco_layer_core PRIVATE saco_layer_search)
saco_layer(metrics    SOURCES src/metrics/*.cpp    PUBLIC saco_layer_map)
saco_layer(smoothing  SOURCES src/smoothing/*.cpp
                      PUBLIC saco_layer_core PRIVATE saco_layer_metrics)
saco_layer(planners   SOURCES src/planners/*.cpp src/planners/aco/*.cpp
                      PUBLIC saco_layer_smoothing saco_layer_metrics PRIVATE saco_layer_search)

# --- saco::core: grid, motion model, inflation, planners, smoothing, metrics. Standard library only.
add_library(saco_core INTERFACE)
add_library(saco::core ALIAS saco_core)
target_link_libraries(saco_core INTERFACE saco_layer_planners)
set_target_properties(saco_core PROPERTIES EXPORT_NAME core)
set(SACO_CORE_LAYERS saco_layer_core saco_layer_search saco_layer_map saco_layer_metrics
    saco_layer_smoothing saco_layer_planners)

# --- io (map formats, scene files, JSON, result documents, output files), setup (the plan
# request), experiment (the runner, summaries, reports) and statistics.
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(cairo REQUIRED IMPORTED_TARGET cairo)
# yaml-cpp (ROS map yaml): Debian's 0.7 exports the target `yaml-cpp`, 0.8 `yaml-cpp::yaml-cpp`.
find_package(yaml-cpp REQUIRED)
if(TARGET yaml-cpp::yaml-cpp)
  set(SACO_YAML_CPP_TARGET yaml-cpp::yaml-cpp)
else()
  set(SACO_YAML_CPP_TARGET yaml-cpp)
endif()
# The saco executable links its C++ runtime statically (start-up, below); a shared yaml-cpp would
# load the shared runtime beside it, so a static io layer takes yaml-cpp's archive when there is
# one.
option(SACO_STATIC_YAML_CPP "Link yaml-cpp's static archive into a static saco_io if present" ON)
find_library(SACO_YAML_CPP_ARCHIVE NAMES libyaml-cpp.a)
mark_as_advanced(SACO_YAML_CPP_ARCHIVE)
set(SACO_YAML_CPP_LINK ${SACO_YAML_CPP_TARGET})
set(SACO_YAML_CPP_IS_STATIC OFF)
if(SACO_STATIC_YAML_CPP AND SACO_YAML_CPP_ARCHIVE AND NOT BUILD_SHARED_LIBS)
  set(SACO_YAML_CPP_LINK ${SACO_YAML_CPP_ARCHIVE})
  set(SACO_YAML_CPP_IS_STATIC ON)
else()
  get_target_property(_saco_yaml_cpp_type ${SACO_YAML_CPP_TARGET} TYPE)
  if(_saco_yaml_cpp_type STREQUAL "STATIC_LIBRARY")
    set(SACO_YAML_CPP_IS_STATIC ON)
  endif()
endif()
# The output-file sources the picture module needs as well (atomic writes, palette and axis
# numbers), compiled once: their objects go into the io layer and, as an archive whose symbols
# the module does not export, into the module.
set(SACO_IO_MODULE_SOURCES ${PROJECT_SOURCE_DIR}/src/io/atomic_file.cpp
    ${PROJECT_SOURCE_DIR}/src/io/plot.cpp)
add_library(saco_io_module_objects OBJECT ${SACO_IO_MODULE_SOURCES})
target_link_libraries(saco_io_module_objects PUBLIC saco_layer_core)
set_target_properties(saco_io_module_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
saco_set_warnings(saco_io_module_objects)
add_library(saco_io_module_archive STATIC $<TARGET_OBJECTS:saco_io_module_objects>)
saco_layer(io         SOURCES src/io/*.cpp EXCLUDE ${SACO_IO_MODULE_SOURCES}
                      PUBLIC saco_layer_planners nlohmann_json::nlohmann_json
                      PRIVATE PNG::PNG ${SACO_YAML_CPP_LINK} ${CMAKE_DL_LIBS})
target_sources(saco_layer_io PRIVATE $<TARGET_OBJECTS:saco_io_module_objects>)
# The archive has no target to carry its headers: take the target's (Debian: /usr/include).
target_include_directories(saco_layer_io SYSTEM PRIVATE
  $<TARGET_PROPERTY:${SACO_YAML_CPP_TARGET},INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(saco_layer_io PRIVATE SACO_VERSION="${PROJECT_VERSION}")
saco_layer(generate   SOURCES src/generate/*.cpp   PUBLIC saco_layer_io)
saco_layer(setup      SOURCES src/setup/*.cpp      PUBLIC saco_layer_io)
saco_layer(experiment SOURCES src/experiment/*.cpp
                      PUBLIC saco_layer_setup saco_layer_statistics)

add_library(saco_io INTERFACE)
add_library(saco::io ALIAS saco_io)
target_link_libraries(saco_io INTERFACE saco_layer_experiment saco_layer_generate)
set_target_properties(saco_io PROPERTIES EXPORT_NAME io)
set(SACO_IO_LAYERS saco_layer_io saco_layer_generate saco_layer_setup saco_layer_statistics saco_layer_experiment)
# The packages a user of the installed saco::io must find (cmake/sacoConfig.cmake.in): the ones
# its interface needs, and for a static io layer the ones it links privately too. A new package
# linked to an io..experiment layer goes here as well ("name [version]"); tests/package builds a
# consumer of it.
set(SACO_IO_PUBLIC_PACKAGES "nlohmann_json 3.10")
set(SACO_IO_PRIVATE_PACKAGES "PNG" "yaml-cpp")

# --- the picture module: the cairo drawing code, loaded by the io layer on the first picture, so
# that a program that draws nothing does not load cairo and its libraries (src/io/plot_api.hpp).
file(GLOB SACO_PLOT_SOURCES CONFIGURE_DEPENDS src/plot/*.cpp)
add_library(saco_plot MODULE ${SACO_PLOT_SOURCES})
target_link_libraries(saco_plot PRIVATE saco_io_module_archive saco_layer_core PkgConfig::cairo)
target_link_options(saco_plot PRIVATE -Wl,--exclude-libs,ALL)
# Every symbol resolved at link time, except under the sanitizers: clang leaves their runtime to
# the program that loads the module.
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  target_link_options(saco_plot PRIVATE -Wl,--no-undefined)
endif()
set_target_properties(saco_plot PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
saco_set_warnings(saco_plot)
add_dependencies(saco_layer_io saco_plot)
target_compile_definitions(saco_layer_io PRIVATE
  SACO_PLOT_BUILD_PATH="$<TARGET_FILE:saco_plot>"
  SACO_PLOT_INSTALL_PATH="${CMAKE_INSTALL_FULL_LIBDIR}/$<TARGET_FILE_NAME:saco_plot>"
  SACO_PLOT_FILE_NAME="$<TARGET_FILE_NAME:saco_plot>")
install(TARGETS saco_plot LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# --- the viewer server module (saco serve, docs/viewer.md): saco's own HTTP layer (src/serve/
# http*.cpp, POSIX sockets and epoll), saco::io and the page of web/viewer/ compiled in, loaded by
# the io layer's run_viewer_server (src/io/viewer_server.cpp) so that no other command carries it.
set(SACO_SERVE_FILE_NAME ${CMAKE_SHARED_MODULE_PREFIX}saco_serve${CMAKE_SHARED_MODULE_SUFFIX})
target_compile_definitions(saco_layer_io PRIVATE
  SACO_DATA_DIR="${PROJECT_SOURCE_DIR}/data/maps"
  SACO_MAPS_INSTALL_DIR="${CMAKE_INSTALL_DATADIR}/saco/maps"
  SACO_SERVE_BUILD_PATH="${PROJECT_BINARY_DIR}/${SACO_SERVE_FILE_NAME}"
  SACO_SERVE_INSTALL_PATH="${CMAKE_INSTALL_FULL_LIBDIR}/${SACO_SERVE_FILE_NAME}"
  SACO_SERVE_FILE_NAME="${SACO_SERVE_FILE_NAME}")
# The request parser alone (standard library only): the server and the fuzz target share it.
add_library(saco_http_parser STATIC src/serve/http_parser.cpp)
set_target_properties(saco_http_parser PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_features(saco_http_parser PUBLIC cxx_std_20)
saco_set_warnings(saco_http_parser)
include(cmake/SacoEmbed.cmake)
# The page and every ES module of web/viewer/ (a new module is embedded without listing it here).
file(GLOB _saco_viewer_modules CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/web/viewer/*.js)
set(_saco_viewer_files ${PROJECT_SOURCE_DIR}/web/viewer/index.html
    ${PROJECT_SOURCE_DIR}/web/viewer/viewer.css ${_saco_viewer_modules})
saco_embed_files(${PROJECT_BINARY_DIR}/generated/viewer_assets.hpp ${_saco_viewer_files})
add_library(saco_serve MODULE src/serve/server.cpp src/serve/http_server.cpp
                              ${PROJECT_BINARY_DIR}/generated/viewer_assets.hpp)
target_include_directories(saco_serve PRIVATE ${PROJECT_BINARY_DIR}/generated)
# The shared yaml-cpp right after the io layer (whose ros_map.cpp uses it) and ahead of the io
# layer's archive of yaml-cpp, whose objects are not position independent.
target_link_libraries(saco_serve PRIVATE saco_http_parser saco_layer_setup saco_layer_io
                                         ${SACO_YAML_CPP_TARGET}
                                         Threads::Threads)
target_link_options(saco_serve PRIVATE -Wl,--exclude-libs,ALL)
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  target_link_options(saco_serve PRIVATE -Wl,--no-undefined)
endif()
set_target_properties(saco_serve PROPERTIES CXX_VISIBILITY_PRESET hidden
                      VISIBILITY_INLINES_HIDDEN ON LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
saco_set_warnings(saco_serve)
install(TARGETS saco_serve LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# The serve tests speak to the server with cpp-httplib's client.
pkg_check_modules(httplib QUIET IMPORTED_TARGET cpp-httplib)

if(SACO_BUILD_APP)
  find_package(CLI11 REQUIRED)
  file(GLOB SACO_APP_SOURCES CONFIGURE_DEPENDS apps/saco/*.cpp)
  add_executable(saco ${SACO_APP_SOURCES})
  target_link_libraries(saco PRIVATE saco::io CLI11::CLI11)
  if(TARGET saco_serve)
    add_dependencies(saco saco_serve)  # loaded by saco serve
  endif()
  target_compile_definitions(saco PRIVATE SACO_VERSION="${PROJECT_VERSION}")
  saco_set_warnings(saco)
  # The C++ runtime linked in: 1.5 ms less start-up per query (docs/performance.md). Not under
  # the sanitizers, whose runtimes expect the shared one.
  option(SACO_STATIC_CXX_RUNTIME "Link libstdc++ and libgcc into the saco executable" ON)
  # Nor with shared saco libraries, which use the shared one, nor with a shared yaml-cpp (C++ too:
  # it would load the shared runtime beside the static one).
  if(SACO_STATIC_CXX_RUNTIME AND NOT BUILD_SHARED_LIBS AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize"
     AND SACO_YAML_CPP_IS_STATIC
     AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_link_options(saco PRIVATE -static-libstdc++ -static-libgcc)
  endif()
  install(TARGETS saco RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  # The bundled maps (3 MB): `saco serve`'s default folder in an installed tree.
  install(DIRECTORY data/maps/ DESTINATION ${CMAKE_INSTALL_DATADIR}/saco/maps)
endif()

# --- shared libraries (BUILD_SHARED_LIBS=ON): the layers find each other beside themselves
# (saco_layer above), the io layer the picture module too, the tool them in its lib folder.
if(BUILD_SHARED_LIBS)
  set_target_properties(saco_plot saco_serve PROPERTIES INSTALL_RPATH "$ORIGIN")
  if(TARGET saco)
    set_target_properties(saco PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  endif()
endif()

# --- install + export: find_package(saco [COMPONENTS core io]) gives saco::core and saco::io,
# one targets file per component (its layers and its umbrella), each with only its own
# dependencies (cmake/sacoConfig.cmake.in). The search layer's archive or library is installed
# for the link; its headers are not.
include(CMakePackageConfigHelpers)
install(TARGETS saco_core ${SACO_CORE_LAYERS} EXPORT sacoCoreTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS saco_io ${SACO_IO_LAYERS} EXPORT sacoIoTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/saco DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT sacoCoreTargets NAMESPACE saco:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/saco)
install(EXPORT sacoIoTargets NAMESPACE saco:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/saco)
get_target_property(_saco_io_type saco_layer_io TYPE)
set(SACO_IO_CONFIG_DEPENDENCIES ${SACO_IO_PUBLIC_PACKAGES})
if(_saco_io_type STREQUAL "STATIC_LIBRARY")
  list(APPEND SACO_IO_CONFIG_DEPENDENCIES ${SACO_IO_PRIVATE_PACKAGES})
endif()
configure_package_config_file(cmake/sacoConfig.cmake.in
  ${PROJECT_BINARY_DIR}/sacoConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/saco)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/sacoConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/sacoConfig.cmake ${PROJECT_BINARY_DIR}/sacoConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/saco)

if(SACO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SACO_FUZZ)
  add_subdirectory(fuzz)
endif()

# --- the Python package saco (python/, docs/python.md), for Debian's /usr/bin/python3 unless
# Python3_EXECUTABLE or $PYTHON names another. On when pybind11 and numpy are found; off under the
# sanitizers (the interpreter does not load their runtimes).
if(NOT DEFINED Python3_EXECUTABLE)
  if(DEFINED ENV{PYTHON})
    set(Python3_EXECUTABLE "$ENV{PYTHON}")
  else()
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
endif()
set(_saco_python_default OFF)
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  find_package(Python3 3.8 QUIET COMPONENTS Interpreter Development.Module NumPy)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(_saco_python_default ON)
  else()
    message(STATUS "pybind11 or numpy for ${Python3_EXECUTABLE} not found: Python package not "
                   "built (scripts/deps.sh installs them)")
  endif()
endif()
option(SACO_BUILD_PYTHON "Build the Python package saco (pybind11)" ${_saco_python_default})
if(SACO_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(SACO_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: micro-benchmarks not built")
  endif()
endif()
