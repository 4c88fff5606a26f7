add_executable(intentnav_bench_mapping bench_mapping.cpp)
target_link_libraries(intentnav_bench_mapping PRIVATE intentnav_static intentnav_sim benchmark::benchmark)

add_executable(intentnav_bench_sim_render bench_sim_render.cpp)
target_link_libraries(intentnav_bench_sim_render PRIVATE intentnav_static intentnav_sim benchmark::benchmark)

add_executable(intentnav_bench_navigator bench_navigator.cpp)
target_link_libraries(intentnav_bench_navigator PRIVATE intentnav_static intentnav_sim benchmark::benchmark)

add_executable(intentnav_bench_base_controller bench_base_controller.cpp)
target_link_libraries(intentnav_bench_base_controller PRIVATE intentnav_can intentnav_sim_can benchmark::benchmark)

if(INTENTNAV_WITH_TORCH)
  add_executable(intentnav_bench_selector bench_selector.cpp)
  target_link_libraries(intentnav_bench_selector PRIVATE intentnav_static intentnav_learned_objects
    benchmark::benchmark)
  if(NOT INTENTNAV_REFERENCE_MODEL_DIR)
    set(INTENTNAV_REFERENCE_MODEL_DIR ${PROJECT_BINARY_DIR}/tests/reference_model)
  endif()
  target_compile_definitions(intentnav_bench_selector PRIVATE
    INTENTNAV_REFERENCE_MODEL_DIR="${INTENTNAV_REFERENCE_MODEL_DIR}")
endif()

add_executable(intentnav_bench_candidates bench_candidates.cpp)
target_link_libraries(intentnav_bench_candidates PRIVATE intentnav_static benchmark::benchmark)

# Bit-identity probe: dumps maps and frontiers of fixed frame sequences (docs/performance.md).
add_executable(intentnav_map_equivalence_dump map_equivalence_dump.cpp)
target_link_libraries(intentnav_map_equivalence_dump PRIVATE intentnav_static intentnav_sim)

# Fixed-iteration driver for callgrind instruction counts (docs/performance.md). Linked
# --as-needed so it does not load the codec libraries whose start-up valgrind cannot run.
add_executable(intentnav_map_profile_driver map_profile_driver.cpp)
target_link_libraries(intentnav_map_profile_driver PRIVATE intentnav_static intentnav_sim)
target_link_options(intentnav_map_profile_driver PRIVATE LINKER:--as-needed)
