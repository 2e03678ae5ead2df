# Performance benchmarks (Google Benchmark), not part of ctest. See docs/solvers.md.
find_package(benchmark REQUIRED)

add_executable(fem_bench bench_sparse_solver.cpp)
target_compile_definitions(fem_bench PRIVATE NDEBUG SORO_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
target_compile_options(fem_bench PRIVATE -Wall -Wextra)
target_link_libraries(fem_bench PRIVATE soro_fem benchmark::benchmark)

# Use the project's force field and mesh reader when they are built (they are optional here so
# that the benchmark builds while those layers are written; otherwise a stand-in stiffness is used).
get_target_property(_soro_fem_sources soro_fem SOURCES)
if("LinearTetrahedronFEM.cpp" IN_LIST _soro_fem_sources)
  target_compile_definitions(fem_bench PRIVATE SORO_BENCH_LINEAR_FEM=1)
endif()
if(TARGET soro_mesh)
  target_compile_definitions(fem_bench PRIVATE SORO_BENCH_MESH_READER=1)
  target_link_libraries(fem_bench PRIVATE soro_mesh)
endif()
