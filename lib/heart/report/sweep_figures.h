#pragma once
// The sensitivity figures of a sweep, drawn by gnuplot: for a one-at-a-time design, the LV
// and RV volume, flow and pressure over the beat at each level of each parameter (the paper's
// Figs. 5-8); for a grid design, the map of LV V_min over the two parameters (Fig. 9).
#include <filesystem>
#include <vector>

#include "heart/calibrate/collect.h"
#include "heart/calibrate/design.h"
#include "heart/cli/output_files.h"

namespace heart::report {

// One PNG per parameter, out_dir/oat_<key>.png (through out); returns the files.
std::vector<std::filesystem::path> oat_figures(const std::filesystem::path& folder,
                                               const calibrate::Study& study,
                                               const std::filesystem::path& out_dir,
                                               cli::OutputFiles& out);

// out_dir/grid_LV_V_min.png (through out)
std::filesystem::path grid_figure(const calibrate::Study& study, const calibrate::Collected& c,
                                  const std::filesystem::path& out_dir, cli::OutputFiles& out);

}  // namespace heart::report
