#pragma once
// CHOLMOD's OpenMP parallel regions run on the calling thread, without libgomp's fork and join.
//
// Why: CHOLMOD's supernodal factorization (SuiteSparse 5.12) opens a parallel region with
// num_threads(4) for the small scatter and clear loops of every supernode. libgomp pays a futex
// system call per region even when OMP_THREAD_LIMIT=1 leaves a team of one thread: about 1900 per
// factorization of the SoftRobots Diamond mesh, measured as 2/3 of its time (10.4 ms against
// 3.6 ms without; docs/solvers.md). Without OMP_THREAD_LIMIT it starts four threads for loops of a
// few hundred entries, slower still. The factorization's real work is in BLAS (OpenBLAS's own
// threads, setBlasThreads()), which this does not touch.
//
// How (CholmodOpenMP.cpp): soro defines GOMP_parallel, the libgomp entry point that gcc's
// `#pragma omp parallel` calls; a region opened from libcholmod's code runs as fn(data), a team of
// one thread; a region opened from anywhere else (a plugin built with -fopenmp) goes on to libgomp.

namespace soro::fem {

// True when libcholmod's code was found in the process, so that its regions run inline.
bool cholmodRegionsRunInline();
// Parallel regions run inline so far in this process (for tests and benchmarks).
long getInlineParallelRegionCount();

}  // namespace soro::fem
