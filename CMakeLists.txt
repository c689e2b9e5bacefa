cmake_minimum_required(VERSION 3.20)
project(keeler VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only C++20 library for planet-debris-disk dynamics")

# Tests, examples, benchmarks and install rules are on by default only when
# keeler is the top-level project, so add_subdirectory users get just the target.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(KEELER_TOP_LEVEL ON)
else()
  set(KEELER_TOP_LEVEL OFF)
endif()
option(KEELER_BUILD_TESTS      "Build the Catch2 test suite"               ${KEELER_TOP_LEVEL})
option(KEELER_BUILD_EXAMPLES   "Build the example programs"                ${KEELER_TOP_LEVEL})
option(KEELER_BUILD_BENCHMARKS "Build the Google Benchmark executable"     ${KEELER_TOP_LEVEL})
option(KEELER_BUILD_FUZZERS    "Build the libFuzzer drivers (Clang)"       OFF)
option(KEELER_INSTALL          "Generate install and export rules"         ${KEELER_TOP_LEVEL})
option(KEELER_NATIVE "Compile tests, examples and benchmarks with -O3 -march=native" ON)
option(KEELER_WERROR "Treat warnings in keeler's own tests, examples and benchmarks as errors" OFF)
option(KEELER_WITH_MPI "Build the MPI layer's tests, examples and benchmarks (keeler/parallel/mpi.hpp) if MPI is found" ON)
set(KEELER_MARCH "" CACHE STRING "-march for keeler's own programs instead of native (e.g. x86-64-v3)")
set(KEELER_REBOUND_SOURCE "" CACHE PATH
    "A REBOUND source tree: builds benchmarks/peers, keeler and REBOUND side by side (docs/peers.md); never a dependency")

include(GNUInstallDirs)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)

add_library(keeler INTERFACE)
add_library(keeler::keeler ALIAS keeler)
target_compile_features(keeler INTERFACE cxx_std_20)
target_include_directories(keeler INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(keeler INTERFACE Eigen3::Eigen Boost::headers)

# The optional MPI layer: keeler/parallel/mpi.hpp, header-only like the rest,
# needs only MPI's C bindings (programs that include it link MPI::MPI_CXX, or
# keeler::mpi in this build tree). Off when MPI is absent.
if(KEELER_WITH_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    add_library(keeler_mpi INTERFACE)
    add_library(keeler::mpi ALIAS keeler_mpi)
    target_link_libraries(keeler_mpi INTERFACE keeler MPI::MPI_CXX)
    message(STATUS "keeler: MPI layer on (MPI ${MPI_CXX_VERSION}, ${MPIEXEC_EXECUTABLE})")
  else()
    set(KEELER_WITH_MPI OFF)
    message(STATUS "keeler: MPI not found, the MPI layer's tests and examples are not built")
  endif()
endif()

# The optional FITS writer: keeler/io/fits.hpp needs CFITSIO (Debian
# libcfitsio-dev), found by pkg-config; programs that include it link
# keeler::fits. Off when CFITSIO is absent (the header is then not checked
# and the example writes no FITS images).
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(CFITSIO QUIET IMPORTED_TARGET cfitsio)
endif()
if(CFITSIO_FOUND)
  add_library(keeler_fits INTERFACE)
  add_library(keeler::fits ALIAS keeler_fits)
  target_link_libraries(keeler_fits INTERFACE keeler PkgConfig::CFITSIO)
  message(STATUS "keeler: FITS writer on (CFITSIO ${CFITSIO_VERSION})")
else()
  message(STATUS "keeler: CFITSIO not found, keeler/io/fits.hpp's test and the example's FITS images are not built")
endif()

# Flags for our own programs only; the exported target imposes none of them.
add_library(keeler_project_options INTERFACE)
# -fno-math-errno lets GCC vectorize loops that call std::sqrt (with errno on,
# every sqrt carries a branch to the library for negative arguments); keeler
# never reads errno. Consumers who want the batched kernels vectorized pass
# it too (docs/conventions.md, "Compiler flags").
target_compile_options(keeler_project_options INTERFACE -Wall -Wextra -Wpedantic -fno-math-errno)
if(KEELER_MARCH)
  target_compile_options(keeler_project_options INTERFACE -O3 -march=${KEELER_MARCH})
elseif(KEELER_NATIVE)
  target_compile_options(keeler_project_options INTERFACE -O3 -march=native)
endif()
if(KEELER_WERROR)
  target_compile_options(keeler_project_options INTERFACE -Werror)
endif()
set(KEELER_SANITIZE "" CACHE STRING "Sanitizers for keeler's own programs, e.g. address,undefined")
if(KEELER_SANITIZE)
  target_compile_options(keeler_project_options INTERFACE -fsanitize=${KEELER_SANITIZE}
                         -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(keeler_project_options INTERFACE -fsanitize=${KEELER_SANITIZE})
endif()
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(KEELER_INSTALL)
  include(CMakePackageConfigHelpers)
  install(DIRECTORY include/keeler DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(TARGETS keeler EXPORT keelerTargets)
  install(EXPORT keelerTargets NAMESPACE keeler::
          DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/keeler)
  configure_package_config_file(cmake/keelerConfig.cmake.in
    ${PROJECT_BINARY_DIR}/keelerConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/keeler)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/keelerConfigVersion.cmake
    COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
  install(FILES ${PROJECT_BINARY_DIR}/keelerConfig.cmake
                ${PROJECT_BINARY_DIR}/keelerConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/keeler)
  # keeler.pc finds its prefix relative to its own directory (relocatable).
  file(RELATIVE_PATH KEELER_PC_TO_PREFIX "/prefix/${CMAKE_INSTALL_DATADIR}/pkgconfig" "/prefix")
  if(IS_ABSOLUTE "${CMAKE_INSTALL_DATADIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
    message(FATAL_ERROR "keeler: CMAKE_INSTALL_DATADIR and CMAKE_INSTALL_INCLUDEDIR must be relative for a relocatable package")
  endif()
  configure_file(cmake/keeler.pc.in ${PROJECT_BINARY_DIR}/keeler.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/keeler.pc
          DESTINATION ${CMAKE_INSTALL_DATADIR}/pkgconfig)
endif()

if(KEELER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(KEELER_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(KEELER_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(KEELER_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
