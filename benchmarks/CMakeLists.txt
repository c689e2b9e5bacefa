find_package(benchmark REQUIRED)
add_executable(keeler_benchmarks kepler_drift.bench.cpp wisdom_holman.bench.cpp secular.bench.cpp
                                 disk.bench.cpp bulirsch_stoer.bench.cpp operations.bench.cpp main.bench.cpp)
target_include_directories(keeler_benchmarks PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(keeler_benchmarks PRIVATE keeler::keeler keeler_project_options
                      benchmark::benchmark)

# The flags the benchmarks are compiled with, printed in their context
# (keeler_flags) so that a figure says what build made it; for GCC's
# -march=native also the -march and -mtune it resolves to on this machine
# (an AVX-512 Zen 5 is "znver3" with AVX-512 to GCC 12).
set(keeler_bench_march "")
if(KEELER_MARCH)
  set(keeler_bench_march "-O3 -march=${KEELER_MARCH}")
elseif(KEELER_NATIVE)
  set(keeler_bench_march "-O3 -march=native")
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -march=native -Q --help=target
                    OUTPUT_VARIABLE keeler_native_target ERROR_QUIET)
    string(REGEX MATCH "-march=[ \t]+([^ \t\n]+)" _ "${keeler_native_target}")
    set(keeler_native_march "${CMAKE_MATCH_1}")
    string(REGEX MATCH "-mtune=[ \t]+([^ \t\n]+)" _ "${keeler_native_target}")
    if(keeler_native_march)
      string(APPEND keeler_bench_march " (${keeler_native_march}, tune ${CMAKE_MATCH_1})")
    endif()
  endif()
endif()
string(TOUPPER "${CMAKE_BUILD_TYPE}" keeler_build_type)
string(STRIP "${keeler_bench_march} -fno-math-errno ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${keeler_build_type}}"
       keeler_bench_flags)
string(REGEX REPLACE "  +" " " keeler_bench_flags "${keeler_bench_flags}")
target_compile_definitions(keeler_benchmarks PRIVATE "KEELER_BENCH_FLAGS=\"${keeler_bench_flags}\"")

# keeler and REBOUND side by side (docs/peers.md), when pointed at its source.
if(KEELER_REBOUND_SOURCE)
  add_subdirectory(peers)
endif()

# Strong scaling of the MPI layer: run under mpirun -np 1 and -np 2.
if(KEELER_WITH_MPI)
  add_executable(keeler_mpi_benchmarks mpi_scaling.bench.cpp)
  target_include_directories(keeler_mpi_benchmarks PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(keeler_mpi_benchmarks PRIVATE keeler::mpi keeler_project_options benchmark::benchmark)
  target_compile_definitions(keeler_mpi_benchmarks PRIVATE "KEELER_BENCH_FLAGS=\"${keeler_bench_flags}\"")
endif()

# The same benchmarks compiled (not linked, not run) for AVX2 only
# (x86-64-v3), whatever this build's -march, so that the AVX2 path of the
# kernels cannot stop compiling on an AVX-512 machine. Not
# linked to keeler_project_options: its -march would come after this one.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_library(keeler_benchmarks_x86_64_v3 OBJECT kepler_drift.bench.cpp wisdom_holman.bench.cpp secular.bench.cpp
                                                 disk.bench.cpp bulirsch_stoer.bench.cpp operations.bench.cpp main.bench.cpp)
  target_include_directories(keeler_benchmarks_x86_64_v3 PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(keeler_benchmarks_x86_64_v3 PRIVATE keeler::keeler benchmark::benchmark)
  target_compile_options(keeler_benchmarks_x86_64_v3 PRIVATE -O2 -march=x86-64-v3 -fno-math-errno -Wall -Wextra)
  if(KEELER_WERROR)
    target_compile_options(keeler_benchmarks_x86_64_v3 PRIVATE -Werror)
  endif()
endif()
