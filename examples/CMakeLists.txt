add_executable(kepler_orbit kepler_orbit.cpp)
target_link_libraries(kepler_orbit PRIVATE keeler::keeler keeler_project_options)

# The Fomalhaut example (Chiang et al. 2009, Steps 1-4): examples/fomalhaut.
add_executable(fomalhaut fomalhaut/main.cpp)
target_link_libraries(fomalhaut PRIVATE keeler::keeler keeler_project_options)

# Small programs of DESIGN.md: one planet and a belt, a blow-out grain.
add_executable(planet_belt planet_belt.cpp)
target_link_libraries(planet_belt PRIVATE keeler::keeler keeler_project_options)
add_executable(blowout_grain blowout_grain.cpp)
target_link_libraries(blowout_grain PRIVATE keeler::keeler keeler_project_options)

# The small programs check their own physics and exit nonzero when it fails.
if(KEELER_BUILD_TESTS)
  add_test(NAME example_kepler_orbit COMMAND kepler_orbit)
  add_test(NAME example_blowout_grain COMMAND blowout_grain)
  add_test(NAME example_planet_belt COMMAND planet_belt)
  # The Fomalhaut example refuses bad options and survives a full disk.
  add_test(NAME example_fomalhaut_command_line
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/examples/cli.sh $<TARGET_FILE:fomalhaut>
            ${CMAKE_CURRENT_BINARY_DIR}/cli_work)
  set_tests_properties(example_fomalhaut_command_line PROPERTIES TIMEOUT 600)
endif()
