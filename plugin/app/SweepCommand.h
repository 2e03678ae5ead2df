#pragma once
// soro sweep SWEEP [--jobs N] [--output DIR] [--resume] [--no-figures] [--quiet]   (docs/sweeps.md)
// Under mpirun (OpenMPI's OMPI_COMM_WORLD_SIZE > 1 in the environment) the same command spreads
// the variants over the ranks, `--jobs` threads each; rank 0 validates, chooses the accuracy
// targets, writes every result and the summary.
#include "core/Scene.h"

#include <atomic>
#include <string>

namespace soro::app {

struct SweepCommandOptions {
    std::string sweepFile;
    std::string outputDirectory;  // default soro-out/<sweep file stem>
    int jobs = 1;
    bool resume = false;
    bool quiet = false;
    std::string plotScript;       // plot_sweep.py ("" : no figures)
    SceneOptions scene;           // plugin directories
    const std::atomic<bool>* stop = nullptr;
};

// Exit code: 0 done (failed variants are results), 1 stopped or a runtime failure, 2 a bad sweep.
int runSweepCommand(const SweepCommandOptions& options);

}  // namespace soro::app
