# keeler and REBOUND on the same work (docs/peers.md). REBOUND is compiled
# here from the source tree KEELER_REBOUND_SOURCE names, into a static
# library with the flags its own Makefile uses (C99, _GNU_SOURCE, -O3) and
# the same -march as keeler's programs; nothing of it is installed.
enable_language(C)
set(rebound_src "${KEELER_REBOUND_SOURCE}/src")
if(NOT EXISTS "${rebound_src}/rebound.h")
  message(FATAL_ERROR "KEELER_REBOUND_SOURCE=${KEELER_REBOUND_SOURCE}: no src/rebound.h there (a REBOUND source tree "
                      "is the folder that holds src/, as a clone of github.com/hannorein/rebound)")
endif()
file(GLOB rebound_sources CONFIGURE_DEPENDS "${rebound_src}/*.c")
add_library(keeler_peer_rebound STATIC ${rebound_sources})
target_include_directories(keeler_peer_rebound PUBLIC "${rebound_src}")
target_compile_definitions(keeler_peer_rebound PRIVATE _GNU_SOURCE)
set_target_properties(keeler_peer_rebound PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON)
set(rebound_march native)
if(KEELER_MARCH)
  set(rebound_march ${KEELER_MARCH})
endif()
target_compile_options(keeler_peer_rebound PRIVATE -O3 -march=${rebound_march} -w)
find_library(keeler_librt rt)
target_link_libraries(keeler_peer_rebound PUBLIC m $<$<BOOL:${keeler_librt}>:${keeler_librt}>)

add_executable(rebound_side_by_side rebound_side_by_side.cpp)
target_include_directories(rebound_side_by_side PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/benchmarks)
target_link_libraries(rebound_side_by_side PRIVATE keeler::keeler keeler_project_options keeler_peer_rebound
                      benchmark::benchmark)
