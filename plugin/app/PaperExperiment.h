#pragma once
// `soro experiment paper`: the six experiments of the seed paper (Zhang et al. 2016, Sec. IV,
// Table I, Figures 3-5) on the soro Diamond robot, scenes/paper/{cpc,opc,cpcd,opcd,ctc,otc}.xml
// (docs/control.md, "The paper's experiments"). Each runs its scene for its duration and writes,
// in the output directory:
//   <name>.csv   one row per control sample: time, control_time, the measured and desired
//                effector position, the measured error norm, the plant's true position and error
//                (without the sensor noise), lambda and delta_a per cable (the observer's), the
//                servos' delta_a (the plant's), the saturation flag;
//   table1.csv   experiment,mu,average_error_mm,final_error_mm,max_error_mm,saturated_samples
//                (average = mean of the measured error norm over the control samples, as the
//                paper's Table I);
//   table1.md    the same with the true-error average, the mean over the last 2 s, the paper's
//                figures and the open/closed ratios of the three pairs;
//   fig3_positioning.png, fig4_positioning_disturbance.png, fig5_tracking.png: closed vs open
//                loop error against time (matplotlib, plugin/app/plot_paper.py), when python3
//                with matplotlib is there (otherwise a note; the CSVs and tables are written);
//   <name>.html  the browser viewer of the run (docs/viewer.md; recorded in <name>/view/): the
//                plant and the observer, the cables, the goal and the measured trajectory; one
//                frame per control sample (T = 30 ms), every third one of the tracking runs (at
//                most about 400 frames).
#include "core/Scene.h"

#include <string>
#include <vector>

namespace soro::app {

struct ExperimentOptions {
    std::string scenesDirectory;          // holds paper/*.xml
    std::string outputDirectory = "soro-out/paper";
    std::vector<std::string> only;        // experiment names; empty: all six
    SceneOptions scene;                   // --set (applied to every scene), --plugin-path
    int jobs = 1;                         // experiments run at once (one thread and scene each)
    std::string plotScript;               // plot_paper.py; empty: no figures
    std::string viewerAssets;             // the viewer's three.js and script; empty: no viewer pages
    bool quiet = false;
};

// Runs the experiments; returns the exit code (0, 1 if one failed, 2 for bad options).
int runPaperExperiments(const ExperimentOptions& options);

}  // namespace soro::app
