find_package(Catch2 2.13 REQUIRED)
include(Catch)

# One test file per public header (tests/<same path>.test.cpp), one executable.
add_executable(keeler_tests
  main.test.cpp
  core/config.test.cpp
  core/error.test.cpp
  core/constants.test.cpp
  core/vector.test.cpp
  core/particle_batch.test.cpp
  core/body_field.test.cpp
  core/random.test.cpp
  core/anomaly.test.cpp
  core/elements.test.cpp
  core/kepler_drift.test.cpp
  core/instruction_set.test.cpp
  parallel/thread_pool.test.cpp
  forces/force.test.cpp
  forces/point_mass_gravity.test.cpp
  forces/radiation.test.cpp
  systems/fixed_orbits.test.cpp
  systems/planetary_system.test.cpp
  integrate/removal.test.cpp
  integrate/observer.test.cpp
  integrate/wisdom_holman.test.cpp
  integrate/symplectic_corrector.test.cpp
  integrate/bulirsch_stoer_parts.test.cpp
  integrate/bulirsch_stoer.test.cpp
  integrate/bulirsch_stoer_floor.test.cpp
  systems/planet_ephemeris.test.cpp
  integrate/integrator_contract.test.cpp
  integrate/integrator.test.cpp
  integrate/driver.test.cpp
  integrate/ensemble.test.cpp
  secular/laplace_coefficients.test.cpp
  secular/laplace_lagrange.test.cpp
  secular/forced_orbit.test.cpp
  disk/grains.test.cpp
  disk/eccentric_grid.test.cpp
  disk/wire_binning.test.cpp
  disk/optical_depth.test.cpp
  disk/power_law_belt.test.cpp
  observe/phase_function.test.cpp
  observe/sky_view.test.cpp
  observe/scattered_light.test.cpp
  io/npy.test.cpp
  io/csv.test.cpp
  io/replace_file.test.cpp
  io/checkpoint.test.cpp
  io/directory_lock.test.cpp
  keeler.test.cpp)
target_link_libraries(keeler_tests PRIVATE keeler::keeler keeler_project_options Catch2::Catch2)
if(TARGET keeler::fits)
  target_sources(keeler_tests PRIVATE io/fits.test.cpp)
  target_link_libraries(keeler_tests PRIVATE keeler::fits)
endif()
target_include_directories(keeler_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(keeler_tests PRIVATE
  KEELER_PROJECT_VERSION_MAJOR=${PROJECT_VERSION_MAJOR}
  KEELER_PROJECT_VERSION_MINOR=${PROJECT_VERSION_MINOR}
  KEELER_PROJECT_VERSION_PATCH=${PROJECT_VERSION_PATCH})
catch_discover_tests(keeler_tests)

# The Fomalhaut example's code, under test in its own executable, built
# where the example's dependency for its run files (toml++) is installed;
# the library's tests above need none of the example's dependencies.
find_path(KEELER_TOMLPP_INCLUDE toml++/toml.h)
if(KEELER_TOMLPP_INCLUDE)
  add_executable(keeler_example_tests main.test.cpp examples/fomalhaut.test.cpp examples/fomalhaut_config.test.cpp)
  target_link_libraries(keeler_example_tests PRIVATE keeler::keeler keeler_project_options Catch2::Catch2)
  target_include_directories(keeler_example_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/examples)
  target_include_directories(keeler_example_tests SYSTEM PRIVATE ${KEELER_TOMLPP_INCLUDE})
  target_compile_definitions(keeler_example_tests PRIVATE KEELER_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
  catch_discover_tests(keeler_example_tests PROPERTIES LABELS example)
endif()

# The Fomalhaut calibration run for real at small scale (about a minute):
# its own executable, label "long" (CI's sanitizer step does not build it:
# under ASan it would take ten).
option(KEELER_LONG_TESTS "Build the long tests (keeler_long_tests, label long)" ON)
if(KEELER_LONG_TESTS)
  add_executable(keeler_long_tests main.test.cpp examples/fomalhaut_calibration_run.test.cpp)
  target_link_libraries(keeler_long_tests PRIVATE keeler::keeler keeler_project_options Catch2::Catch2)
  target_include_directories(keeler_long_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/examples)
  catch_discover_tests(keeler_long_tests PROPERTIES LABELS long TIMEOUT 900)
endif()

# Every public header compiles on its own: one translation unit per header.
file(GLOB_RECURSE keeler_public_headers RELATIVE ${PROJECT_SOURCE_DIR}/include
     ${PROJECT_SOURCE_DIR}/include/keeler/*.hpp)
if(NOT KEELER_WITH_MPI)
  list(REMOVE_ITEM keeler_public_headers keeler/parallel/mpi.hpp)
endif()
if(NOT TARGET keeler::fits)
  list(REMOVE_ITEM keeler_public_headers keeler/io/fits.hpp)
endif()
set(standalone_sources "")
foreach(h IN LISTS keeler_public_headers)
  string(MAKE_C_IDENTIFIER "${h}" id)
  set(src ${CMAKE_CURRENT_BINARY_DIR}/standalone/${id}.cpp)
  file(WRITE ${src}.in "#include <${h}>\n#include <${h}>\n")
  configure_file(${src}.in ${src} COPYONLY)
  list(APPEND standalone_sources ${src})
endforeach()
# (A compile-time check only: a sanitizer build, whose tests run, may leave
# it out with -DKEELER_HEADER_CHECK=OFF.)
option(KEELER_HEADER_CHECK "Compile every public header on its own" ON)
if(KEELER_HEADER_CHECK)
  add_library(keeler_standalone_headers OBJECT ${standalone_sources})
  target_link_libraries(keeler_standalone_headers PRIVATE keeler::keeler $<$<BOOL:${KEELER_WITH_MPI}>:MPI::MPI_CXX>
                        $<TARGET_NAME_IF_EXISTS:keeler_fits>)
  target_compile_options(keeler_standalone_headers PRIVATE -Wall -Wextra -Wpedantic -Werror)
endif()

# The three ways an outside project consumes keeler (find_package after
# install, add_subdirectory, pkg-config), each built from scratch.
add_test(NAME consumers
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/consumer_work)
set_tests_properties(consumers PROPERTIES TIMEOUT 600 LABELS build)

# Misuses of the templates are compile errors that say what is wrong: each
# file compiles with -DKEELER_CORRECT and fails without it, with the message.
function(keeler_compile_fail name expect)
  add_test(NAME compile_fail_${name}
    COMMAND ${CMAKE_COMMAND} -D CXX=${CMAKE_CXX_COMPILER}
            -D SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/${name}.cpp
            -D "EXPECT=${expect}"
            -D "INCLUDES=${PROJECT_SOURCE_DIR}/include;$<JOIN:$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>,;>;${Boost_INCLUDE_DIRS}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/check.cmake)
  set_tests_properties(compile_fail_${name} PROPERTIES LABELS build)
endfunction()
keeler_compile_fail(gravity_twice_wisdom_holman "gravity is counted twice")
keeler_compile_fail(gravity_twice_bulirsch_stoer "gravity is counted twice")
keeler_compile_fail(velocity_dependent_without_opt_in "Wrap it as keeler::midpoint_kick")
keeler_compile_fail(not_a_force_policy "is not a force policy")
keeler_compile_fail(not_a_removal_rule "is not a removal rule")
keeler_compile_fail(not_a_planetary_system "planetary_system")
keeler_compile_fail(observer_without_times "observer")
keeler_compile_fail(carries_planets_without_reset "reset_system")
keeler_compile_fail(not_a_phase_function "phase_function")

# A doc's fenced block: the first block opened by `fence` (```cpp, or ```
# for text) after the marker, written to out at configure time, so that the
# doc is the source of the code it shows and of what it says it prints.
function(keeler_extract_block doc marker fence out)
  file(READ ${doc} text)
  string(FIND "${text}" "${marker}" b)
  if(b EQUAL -1)
    message(FATAL_ERROR "${doc}: no '${marker}'")
  endif()
  string(SUBSTRING "${text}" ${b} -1 rest)
  string(FIND "${rest}" "${fence}\n" f)
  string(LENGTH "${fence}\n" skip)
  math(EXPR start "${f} + ${skip}")
  string(SUBSTRING "${rest}" ${start} -1 body)
  string(FIND "${body}" "\n```" stop)
  math(EXPR len "${stop} + 1")
  string(SUBSTRING "${body}" 0 ${len} block)
  file(WRITE ${out} "${block}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${doc})
endfunction()

# The README's first program is this test's code, what it prints is the
# block after it, and docs/index.md opens with the same program.
keeler_extract_block(${PROJECT_SOURCE_DIR}/README.md "<!-- first-program: begin -->" "```cpp"
                     ${CMAKE_CURRENT_BINARY_DIR}/readme_program.cpp)
keeler_extract_block(${PROJECT_SOURCE_DIR}/README.md "<!-- first-program-output: begin -->" "```"
                     ${CMAKE_CURRENT_BINARY_DIR}/readme_program_output.txt)
keeler_extract_block(${PROJECT_SOURCE_DIR}/docs/index.md "<!-- first-program: begin -->" "```cpp"
                     ${CMAKE_CURRENT_BINARY_DIR}/index_program.cpp)
add_executable(readme_program ${CMAKE_CURRENT_BINARY_DIR}/readme_program.cpp)
target_link_libraries(readme_program PRIVATE keeler::keeler keeler_project_options)
add_test(NAME readme_program
  COMMAND ${CMAKE_COMMAND} -D PROGRAM=$<TARGET_FILE:readme_program>
          -D EXPECTED=${CMAKE_CURRENT_BINARY_DIR}/readme_program_output.txt
          -P ${CMAKE_CURRENT_SOURCE_DIR}/readme/check_output.cmake)
add_test(NAME readme_program_in_docs
  COMMAND ${CMAKE_COMMAND} -E compare_files ${CMAKE_CURRENT_BINARY_DIR}/readme_program.cpp
          ${CMAKE_CURRENT_BINARY_DIR}/index_program.cpp)

# docs/extending.md's programs: each extracted from the page, built and run
# (each checks its own physics and returns non-zero if the check fails).
foreach(part force removal system integrator)
  keeler_extract_block(${PROJECT_SOURCE_DIR}/docs/extending.md "<!-- program: ${part} -->" "```cpp"
                       ${CMAKE_CURRENT_BINARY_DIR}/extending_${part}.cpp)
  add_executable(extending_${part} ${CMAKE_CURRENT_BINARY_DIR}/extending_${part}.cpp)
  target_link_libraries(extending_${part} PRIVATE keeler::keeler keeler_project_options)
  add_test(NAME extending_${part} COMMAND extending_${part})
endforeach()

# The Kepler drift over random conics (tests/tools/kepler_sweep.cpp): 10^6 of
# them here; `build/tests/kepler_sweep --count 1e8` runs the full sweep.
add_executable(kepler_sweep tools/kepler_sweep.cpp)
target_link_libraries(kepler_sweep PRIVATE keeler::keeler keeler_project_options)
target_include_directories(kepler_sweep PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME kepler_sweep_1e6 COMMAND kepler_sweep --count 1000000)
set_tests_properties(kepler_sweep_1e6 PROPERTIES TIMEOUT 600)

# The hot loops vectorize for AVX2 (x86-64-v3) and for AVX-512 (x86-64-v4),
# whatever this build's own -march: each loop marked "// vectorizes:" in
# these headers must be in the compiler's vectorization report; without any
# -march ("default"), in the AVX2 and AVX-512 versions the run-time dispatch
# chooses from.
foreach(march default x86-64-v3 x86-64-v4)
  add_test(NAME vectorize_${march}
    COMMAND ${CMAKE_COMMAND} -D CXX=${CMAKE_CXX_COMPILER} -D MARCH=${march}
            -D SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/vectorize/kernels.cpp
            -D ROOT=${PROJECT_SOURCE_DIR}/include
            -D "HEADERS=keeler/core/kepler_drift.hpp;keeler/forces/point_mass_gravity.hpp;keeler/integrate/removal.hpp;keeler/systems/fixed_orbits.hpp;keeler/systems/planet_ephemeris.hpp;keeler/forces/force.hpp;keeler/integrate/wisdom_holman.hpp"
            -D "INCLUDES=$<JOIN:$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>,;>;${Boost_INCLUDE_DIRS}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/vectorize/check.cmake)
  set_tests_properties(vectorize_${march} PROPERTIES LABELS build)
endforeach()

# The MPI layer (keeler/parallel/mpi.hpp): one ensemble and one survey under
# mpirun -np 1, 2 and 3 against one process, byte for byte; a job killed
# mid-run and restarted on another number of ranks (tests/mpi/run.sh).
if(KEELER_WITH_MPI)
  add_executable(mpi_ensemble mpi/mpi_ensemble.cpp)
  target_link_libraries(mpi_ensemble PRIVATE keeler::mpi keeler_project_options)
  add_test(NAME mpi_ensemble
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/run.sh ensemble ${MPIEXEC_EXECUTABLE}
            $<TARGET_FILE:mpi_ensemble> ${CMAKE_CURRENT_BINARY_DIR}/mpi_work/ensemble)
  set_tests_properties(mpi_ensemble PROPERTIES TIMEOUT 900 LABELS mpi RUN_SERIAL TRUE)
endif()
