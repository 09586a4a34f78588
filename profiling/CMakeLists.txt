# Benchmarks: each prints one JSON object on stdout (docs/benchmarks.md).
add_executable(semex_bench_render bench_render.cpp)
target_compile_options(semex_bench_render PRIVATE ${SEMEX_WARNINGS})
target_link_libraries(semex_bench_render PRIVATE semex_mission CLI11::CLI11)

add_executable(semex_bench_map bench_map.cpp)
target_compile_options(semex_bench_map PRIVATE ${SEMEX_WARNINGS})
target_link_libraries(semex_bench_map PRIVATE semex_mission CLI11::CLI11)

add_executable(semex_bench_plan bench_plan.cpp)
target_compile_options(semex_bench_plan PRIVATE ${SEMEX_WARNINGS})
target_link_libraries(semex_bench_plan PRIVATE semex_mission CLI11::CLI11 spdlog::spdlog)

add_executable(semex_bench_seg bench_seg.cpp)
target_compile_options(semex_bench_seg PRIVATE ${SEMEX_WARNINGS})
target_link_libraries(semex_bench_seg PRIVATE semex_mission CLI11::CLI11)
