# A user's project against the installed package (tests/package/CMakeLists.txt runs it):
#   default                   find_package(saco) and a program of saco::core and saco::io
#   -DSACO_CONSUMER_ISOLATED=ON  nothing findable but CMAKE_PREFIX_PATH (the saco prefix) and
#                             <Package>_DIR given on the command line: not /usr, not PATH
#   -DSACO_CONSUMER_IO=OFF    saco::core only
#   -DSACO_EXPECT_SHARED=ON   the targets must be shared libraries
cmake_minimum_required(VERSION 3.22)
project(saco_consumer LANGUAGES CXX)
option(SACO_CONSUMER_ISOLATED "find nothing outside CMAKE_PREFIX_PATH" OFF)
option(SACO_CONSUMER_IO "build the program of saco::io too" ON)
option(SACO_EXPECT_SHARED "saco's libraries are shared" OFF)

# Packages saco::io uses (publicly or privately) that a user of saco::core must not need.
set(saco_io_dependencies nlohmann_json PNG yaml-cpp PkgConfig)

if(SACO_CONSUMER_ISOLATED)
  set(CMAKE_FIND_USE_CMAKE_SYSTEM_PATH FALSE)
  set(CMAKE_FIND_USE_SYSTEM_ENVIRONMENT_PATH FALSE)
  set(CMAKE_FIND_USE_CMAKE_ENVIRONMENT_PATH FALSE)
  set(CMAKE_FIND_USE_PACKAGE_REGISTRY FALSE)
  set(CMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY FALSE)
endif()

if(NOT SACO_CONSUMER_IO)
  # saco::core alone: by component, and with no components (io is then optional).
  find_package(saco 0.1 REQUIRED COMPONENTS core)
  find_package(saco 0.1 REQUIRED)
  if(SACO_CONSUMER_ISOLATED)
    if(TARGET saco::io OR saco_io_FOUND)
      message(FATAL_ERROR "saco::io was loaded without its dependencies")
    endif()
    # Asking for io by name must fail here, with a message, not half-define saco::io.
    find_package(saco 0.1 QUIET COMPONENTS io)
    if(saco_FOUND OR TARGET saco::io)
      message(FATAL_ERROR "find_package(saco COMPONENTS io) succeeded without io's dependencies")
    endif()
    message(STATUS "find_package(saco COMPONENTS io), as expected: ${saco_NOT_FOUND_MESSAGE}")
  endif()
else()
  if(SACO_CONSUMER_ISOLATED)
    find_package(saco 0.1 REQUIRED COMPONENTS io)
  else()
    find_package(saco 0.1 REQUIRED)
    if(NOT TARGET saco::io)
      message(FATAL_ERROR "find_package(saco) did not load saco::io though its dependencies are here")
    endif()
  endif()
endif()

# What proves the isolation: the packages saco::io uses cannot be found here (unless given by
# <Package>_DIR), so the finds above succeeded without them.
if(SACO_CONSUMER_ISOLATED)
  foreach(pkg IN LISTS saco_io_dependencies)
    if(DEFINED ${pkg}_DIR AND EXISTS "${${pkg}_DIR}")
      continue()
    endif()
    find_package(${pkg} QUIET)
    if(${pkg}_FOUND)
      message(FATAL_ERROR "isolation failed: ${pkg} is findable")
    endif()
  endforeach()
endif()

# saco::core and saco::io are umbrellas (INTERFACE targets) over the layer libraries.
if(SACO_EXPECT_SHARED)
  foreach(t saco::layer_core saco::layer_planners saco::layer_io saco::layer_experiment)
    if(TARGET ${t})
      get_target_property(type ${t} TYPE)
      if(NOT type STREQUAL "SHARED_LIBRARY")
        message(FATAL_ERROR "${t} is a ${type}, expected a shared library")
      endif()
    endif()
  endforeach()
endif()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE saco::core)
if(SACO_CONSUMER_IO)
  add_executable(consumer_io io_main.cpp)
  target_link_libraries(consumer_io PRIVATE saco::io)
endif()
