add_executable(kepler_orbit kepler_orbit.cpp)
target_link_libraries(kepler_orbit PRIVATE keeler::keeler keeler_project_options)

# The Fomalhaut example (Chiang et al. 2009, Steps 1-4): examples/fomalhaut.
add_executable(fomalhaut fomalhaut/main.cpp)
target_link_libraries(fomalhaut PRIVATE keeler::keeler keeler_project_options)
