# Performance benchmarks (Google Benchmark), not part of ctest. See docs/solvers.md and docs/fem.md.
find_package(benchmark REQUIRED)

add_executable(fem_bench bench_sparse_solver.cpp bench_force_fields.cpp)
target_compile_definitions(fem_bench PRIVATE NDEBUG SORO_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
target_compile_options(fem_bench PRIVATE -Wall -Wextra)
target_link_libraries(fem_bench PRIVATE soro_fem soro_mesh benchmark::benchmark)
