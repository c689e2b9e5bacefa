find_package(benchmark REQUIRED)
add_executable(keeler_benchmarks kepler_drift.bench.cpp wisdom_holman.bench.cpp secular.bench.cpp
                                 disk.bench.cpp bulirsch_stoer.bench.cpp main.bench.cpp)
target_include_directories(keeler_benchmarks PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(keeler_benchmarks PRIVATE keeler::keeler keeler_project_options
                      benchmark::benchmark)

# Strong scaling of the MPI layer: run under mpirun -np 1 and -np 2.
if(KEELER_WITH_MPI)
  add_executable(keeler_mpi_benchmarks mpi_scaling.bench.cpp)
  target_include_directories(keeler_mpi_benchmarks PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(keeler_mpi_benchmarks PRIVATE keeler::mpi keeler_project_options benchmark::benchmark)
endif()
