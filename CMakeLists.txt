cmake_minimum_required(VERSION 3.18)
project(thinshell VERSION 0.1 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS ON) # __float128 in the kernel tests
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(THINSHELL_NATIVE "Tune for this machine's CPU (-march=native)" OFF)
if(THINSHELL_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc)
pkg_check_modules(SLEPC REQUIRED IMPORTED_TARGET SLEPc)
# libyaml (PETSc's YAML reader uses it; petsc-dev depends on libyaml-dev): the case file is
# parsed with it first, so that a malformed one is a user error naming the problem and line.
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)

find_path(METIS_INCLUDE_DIR metis.h REQUIRED)
find_library(METIS_LIBRARY metis REQUIRED)
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)
set(HDF5_PREFER_PARALLEL ON)
find_package(HDF5 REQUIRED COMPONENTS C)

# Kernels: header-only, no PETSc, no MPI (the kernel layer of docs/guide/architecture.md).
add_library(thinshell_kernels INTERFACE)
target_include_directories(thinshell_kernels INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(thinshell_kernels INTERFACE Eigen3::Eigen)

option(THINSHELL_KERNELS_ONLY "Build only the kernels, their tests and benchmarks" OFF)
if(THINSHELL_KERNELS_ONLY)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(bench)
  return()
endif()

file(GLOB_RECURSE THINSHELL_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(FILTER THINSHELL_SOURCES EXCLUDE REGEX ".*/src/app/main\\.cpp$")
add_library(thinshell STATIC ${THINSHELL_SOURCES})
target_include_directories(thinshell PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(thinshell SYSTEM PUBLIC ${METIS_INCLUDE_DIR} ${GMSH_INCLUDE_DIR}
                                                   ${HDF5_INCLUDE_DIRS})
target_link_libraries(thinshell PUBLIC thinshell_kernels PkgConfig::SLEPC PkgConfig::PETSC MPI::MPI_CXX
                                       ${METIS_LIBRARY} ${GMSH_LIBRARY} ${HDF5_C_LIBRARIES})
target_link_libraries(thinshell PRIVATE PkgConfig::YAML)
target_compile_options(thinshell PRIVATE -Wall -Wextra)

add_executable(thinshell_exe src/app/main.cpp)
set_target_properties(thinshell_exe PROPERTIES OUTPUT_NAME thinshell)
target_link_libraries(thinshell_exe PRIVATE thinshell)

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
