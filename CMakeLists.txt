cmake_minimum_required(VERSION 3.13.4)

# Release unless asked otherwise (deal.II's default would be DebugRelease)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE "Release" CACHE STRING "Debug or Release")
endif()

find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
deal_ii_initialize_cached_variables()
project(valvefsi VERSION 0.1.0 LANGUAGES CXX)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# CHOLMOD (SuiteSparse) factorises the symmetric shell tangents
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
# UMFPACK (SuiteSparse) factorises the unsymmetric and indefinite ones
find_library(UMFPACK_LIBRARY umfpack REQUIRED)
# MUMPS (symmetric indefinite LDL^T with pivoting) factorises the symmetric tangents that are
# not positive definite (past limit points, Newton iterates far from equilibrium)
find_path(MUMPS_INCLUDE_DIR dmumps_c.h REQUIRED)
find_library(MUMPS_LIBRARY dmumps REQUIRED)
# the shell assembly loop runs on OpenMP threads
find_package(OpenMP REQUIRED)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

file(GLOB_RECURSE VALVEFSI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/source/*.cc)
list(REMOVE_ITEM VALVEFSI_SOURCES ${CMAKE_SOURCE_DIR}/source/main.cc)

# A shared library: models register themselves from static initialisers, which a static archive
# would drop.
add_library(valvefsi_lib SHARED ${VALVEFSI_SOURCES})
set_target_properties(valvefsi_lib PROPERTIES OUTPUT_NAME valvefsi)
target_include_directories(valvefsi_lib PUBLIC ${CMAKE_SOURCE_DIR}/include)
deal_ii_setup_target(valvefsi_lib)
target_include_directories(valvefsi_lib PRIVATE ${CHOLMOD_INCLUDE_DIR} ${MUMPS_INCLUDE_DIR})
target_link_libraries(valvefsi_lib Eigen3::Eigen ${CHOLMOD_LIBRARY} ${UMFPACK_LIBRARY} ${MUMPS_LIBRARY}
                      OpenMP::OpenMP_CXX)
target_compile_options(valvefsi_lib PRIVATE -Wall -Wextra -Wno-unused-parameter -Wno-missing-field-initializers)

add_executable(valvefsi ${CMAKE_SOURCE_DIR}/source/main.cc)
deal_ii_setup_target(valvefsi)
target_link_libraries(valvefsi valvefsi_lib)
target_compile_options(valvefsi PRIVATE -Wall -Wextra)

# benchmark programs (not run by ctest)
file(GLOB VALVEFSI_BENCHMARKS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/doc/benchmarks/*.cc)
foreach(_bench ${VALVEFSI_BENCHMARKS})
  get_filename_component(_name ${_bench} NAME_WE)
  add_executable(${_name} EXCLUDE_FROM_ALL ${_bench})
  deal_ii_setup_target(${_name})
  target_link_libraries(${_name} valvefsi_lib)
  target_compile_options(${_name} PRIVATE -Wno-missing-braces)
  list(APPEND _bench_targets ${_name})
endforeach()
if(_bench_targets)
  add_custom_target(benchmarks DEPENDS ${_bench_targets})
endif()

enable_testing()
add_subdirectory(tests)
