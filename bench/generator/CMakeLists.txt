add_executable(bench_generator SequentialDeposit_BENCH.cpp)
target_link_libraries(bench_generator PRIVATE arches_generator benchmark::benchmark arches_bench_common arches_warnings)

# Shaking cycle cost against N (docs/shaking.md, "Cost", has the figures).
add_executable(bench_shaking ShakingCycle_BENCH.cpp)
target_link_libraries(bench_shaking PRIVATE arches_generator benchmark::benchmark arches_bench_common arches_warnings)

# CPU per drop-and-roll turn and per cycle at N = 2200 for each preset (docs/shaking.md, "Cost").
add_executable(bench_drop_and_roll DropAndRollTurn_BENCH.cpp)
target_link_libraries(bench_drop_and_roll PRIVATE arches_generator benchmark::benchmark arches_bench_common arches_warnings)

# Numerical-stability campaign of the drop and roll (docs/numerics.md): every turn audited.
add_executable(arches-turn-stress turn_stress.cpp)
target_link_libraries(arches-turn-stress PRIVATE arches_generator_stress CLI11::CLI11 spdlog::spdlog arches_warnings)
