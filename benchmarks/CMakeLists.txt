find_package(benchmark REQUIRED)
add_executable(keeler_benchmarks kepler_drift.bench.cpp wisdom_holman.bench.cpp secular.bench.cpp
                                 disk.bench.cpp bulirsch_stoer.bench.cpp operations.bench.cpp main.bench.cpp)
target_include_directories(keeler_benchmarks PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(keeler_benchmarks PRIVATE keeler::keeler keeler_project_options
                      benchmark::benchmark)

# Strong scaling of the MPI layer: run under mpirun -np 1 and -np 2.
if(KEELER_WITH_MPI)
  add_executable(keeler_mpi_benchmarks mpi_scaling.bench.cpp)
  target_include_directories(keeler_mpi_benchmarks PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(keeler_mpi_benchmarks PRIVATE keeler::mpi keeler_project_options benchmark::benchmark)
endif()

# The same benchmarks compiled (not linked, not run) for AVX2 only
# (x86-64-v3), whatever this build's -march, so that the AVX2 path of the
# kernels cannot stop compiling on an AVX-512 machine (issue 13). Not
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
