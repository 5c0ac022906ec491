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

# --- saco::core: grid, motion model, inflation, planners, smoothing, metrics. Standard library only.
file(GLOB SACO_CORE_SOURCES CONFIGURE_DEPENDS
     src/core/*.cpp src/map/*.cpp src/planners/*.cpp src/planners/aco/*.cpp
     src/smoothing/*.cpp src/metrics/*.cpp)
add_library(saco_core ${SACO_CORE_SOURCES})
add_library(saco::core ALIAS saco_core)
target_include_directories(saco_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(saco_core PUBLIC cxx_std_20)
target_link_libraries(saco_core PUBLIC Threads::Threads)
saco_set_warnings(saco_core)
set_target_properties(saco_core PROPERTIES EXPORT_NAME core POSITION_INDEPENDENT_CODE ON)

# --- saco::io: map formats, scene files, JSON, pictures, experiment runner.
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
# load the shared runtime beside it, so a static saco_io takes yaml-cpp's archive when there is one.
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
file(GLOB SACO_IO_SOURCES CONFIGURE_DEPENDS src/io/*.cpp src/setup/*.cpp src/experiment/*.cpp)
add_library(saco_io ${SACO_IO_SOURCES})
add_library(saco::io ALIAS saco_io)
target_link_libraries(saco_io PUBLIC saco_core nlohmann_json::nlohmann_json
                              PRIVATE PNG::PNG ${SACO_YAML_CPP_LINK} ${CMAKE_DL_LIBS})
# The archive has no target to carry its headers: take the target's (Debian: /usr/include).
target_include_directories(saco_io SYSTEM PRIVATE
  $<TARGET_PROPERTY:${SACO_YAML_CPP_TARGET},INTERFACE_INCLUDE_DIRECTORIES>)
saco_set_warnings(saco_io)
target_compile_definitions(saco_io PRIVATE SACO_VERSION="${PROJECT_VERSION}")
# The packages a user of the installed saco::io must find (cmake/sacoConfig.cmake.in): the ones
# its interface needs, and for a static saco::io the ones it links privately too. A new package
# linked to saco_io goes here as well ("name [version]"); tests/package builds a consumer of it.
set(SACO_IO_PUBLIC_PACKAGES "nlohmann_json 3.10")
set(SACO_IO_PRIVATE_PACKAGES "PNG" "yaml-cpp")

# --- the picture module: the cairo drawing code, loaded by saco::io on the first picture, so
# that a program that draws nothing does not load cairo and its libraries (src/io/plot_api.hpp).
file(GLOB SACO_PLOT_SOURCES CONFIGURE_DEPENDS src/plot/*.cpp)
add_library(saco_plot MODULE ${SACO_PLOT_SOURCES} src/io/plot.cpp src/io/atomic_file.cpp)
target_link_libraries(saco_plot PRIVATE saco_core PkgConfig::cairo)
target_link_options(saco_plot PRIVATE -Wl,--exclude-libs,ALL)
# Every symbol resolved at link time, except under the sanitizers: clang leaves their runtime to
# the program that loads the module.
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  target_link_options(saco_plot PRIVATE -Wl,--no-undefined)
endif()
set_target_properties(saco_plot PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
saco_set_warnings(saco_plot)
add_dependencies(saco_io saco_plot)
target_compile_definitions(saco_io PRIVATE
  SACO_PLOT_BUILD_PATH="$<TARGET_FILE:saco_plot>"
  SACO_PLOT_INSTALL_PATH="${CMAKE_INSTALL_FULL_LIBDIR}/$<TARGET_FILE_NAME:saco_plot>"
  SACO_PLOT_FILE_NAME="$<TARGET_FILE_NAME:saco_plot>")
install(TARGETS saco_plot LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
set_target_properties(saco_io PROPERTIES EXPORT_NAME io POSITION_INDEPENDENT_CODE ON)

# --- the viewer server module (saco serve, docs/viewer.md): saco's own HTTP layer (src/serve/
# http*.cpp, POSIX sockets and epoll), saco::io and the page of web/viewer/ compiled in, loaded by
# saco::io's run_viewer_server (src/io/viewer_server.cpp) so that no other command carries it.
set(SACO_SERVE_FILE_NAME ${CMAKE_SHARED_MODULE_PREFIX}saco_serve${CMAKE_SHARED_MODULE_SUFFIX})
target_compile_definitions(saco_io PRIVATE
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
# The shared yaml-cpp ahead of saco_io's archive of it, whose objects are not position
# independent.
target_link_libraries(saco_serve PRIVATE saco_http_parser saco_io ${SACO_YAML_CPP_TARGET}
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

# --- shared libraries (BUILD_SHARED_LIBS=ON): versioned; installed, they find each other, and
# saco::io the picture module, beside themselves. Symbols keep the default visibility.
set_target_properties(saco_core saco_io PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
if(BUILD_SHARED_LIBS)
  set_target_properties(saco_io saco_plot PROPERTIES INSTALL_RPATH "$ORIGIN")
  if(TARGET saco)
    set_target_properties(saco PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  endif()
endif()

# --- install + export: find_package(saco [COMPONENTS core io]) gives saco::core and saco::io,
# one targets file per component, each with only its own dependencies (cmake/sacoConfig.cmake.in).
include(CMakePackageConfigHelpers)
install(TARGETS saco_core EXPORT sacoCoreTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS saco_io EXPORT sacoIoTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/saco DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT sacoCoreTargets NAMESPACE saco:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/saco)
install(EXPORT sacoIoTargets NAMESPACE saco:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/saco)
get_target_property(_saco_io_type saco_io TYPE)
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
