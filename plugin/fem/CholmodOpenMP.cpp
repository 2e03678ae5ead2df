// CHOLMOD's OpenMP parallel regions run on the calling thread (see CholmodOpenMP.h for why).
//
// gcc compiles `#pragma omp parallel [for schedule(static)]` into a call of libgomp's
//     void GOMP_parallel(void (*fn)(void*), void* data, unsigned num_threads, unsigned flags)
// where fn runs the region's body for the calling thread of the team, splitting any static loop by
// omp_get_num_threads() / omp_get_thread_num(). Called outside a region those two give 1 and 0,
// so fn(data) alone executes the whole region as a team of one thread: a valid OpenMP execution
// (a team may always have one thread), the one OMP_THREAD_LIMIT=1 asks for, without the fork and
// join. libcholmod 3 (SuiteSparse 5.12) imports only GOMP_parallel, omp_get_num_threads and
// omp_get_thread_num (`nm -D libcholmod.so.3`), so no other entry point needs the same care.
//
// This definition interposes libgomp's (the executable and libsoro come before libgomp in the
// dynamic linker's search order). A region opened from any other code (a user's plugin built with
// -fopenmp) is passed on to libgomp's own GOMP_parallel, found with dlvsym(RTLD_NEXT).
#include "fem/CholmodOpenMP.h"

#include <cholmod.h>
#include <dlfcn.h>
#include <link.h>

#include <atomic>
#include <cstdint>

namespace {

using ParallelRegion = void (*)(void (*)(void*), void*, unsigned, unsigned);

// The address range of libcholmod's loaded segments, found once.
struct CodeRange {
    std::uintptr_t begin = 0, end = 0;
    bool contains(const void* address) const {
        const auto a = reinterpret_cast<std::uintptr_t>(address);
        return a >= begin && a < end;
    }
};

// The executable segment of the loaded object that holds cholmod_factorize (libcholmod's code).
CodeRange findCholmodCode() {
    struct Search {
        std::uintptr_t target;
        CodeRange range;
    } search{reinterpret_cast<std::uintptr_t>(&cholmod_factorize), {}};
    dl_iterate_phdr(
        [](dl_phdr_info* object, size_t, void* data) {
            auto* s = static_cast<Search*>(data);
            for (int i = 0; i < object->dlpi_phnum; ++i) {
                const ElfW(Phdr)& segment = object->dlpi_phdr[i];
                if (segment.p_type != PT_LOAD || !(segment.p_flags & PF_X)) continue;
                const std::uintptr_t begin = object->dlpi_addr + segment.p_vaddr;
                if (s->target >= begin && s->target < begin + segment.p_memsz) {
                    s->range = {begin, begin + segment.p_memsz};
                    return 1;
                }
            }
            return 0;
        },
        &search);
    return search.range;
}

const CodeRange& cholmodCode() {
    static const CodeRange range = findCholmodCode();
    return range;
}

ParallelRegion libgompParallel() {
    static const auto real = reinterpret_cast<ParallelRegion>(dlvsym(RTLD_NEXT, "GOMP_parallel", "GOMP_4.0"));
    return real;
}

std::atomic<long> inlineRegions{0};

}  // namespace

extern "C" __attribute__((visibility("default"))) void GOMP_parallel(void (*fn)(void*), void* data,
                                                                      unsigned numThreads, unsigned flags) {
    const ParallelRegion real = libgompParallel();
    if (real && !cholmodCode().contains(__builtin_return_address(0))) {
        real(fn, data, numThreads, flags);
        return;
    }
    inlineRegions.fetch_add(1, std::memory_order_relaxed);
    fn(data);
}

namespace soro::fem {

bool cholmodRegionsRunInline() { return cholmodCode().end > cholmodCode().begin; }

long getInlineParallelRegionCount() { return inlineRegions.load(std::memory_order_relaxed); }

}  // namespace soro::fem
