// The sweep's convergence curves: Trillium's settings that differ only in their basis level form
// one series each (relative MSE against level). A grid that steps the level then shows how the
// error falls with it, and where the truth's own noise stops what the sweep can see
// (error-vs-level.svg / .png beside the other plots).
#pragma once

#include <vector>

#include "pipeline/sweep/plot.h"
#include "pipeline/sweep/tables.h"

namespace trillium::sweep {

// One series per group of "prt" rows that agree on everything a setting has but its level (mode,
// budget, encoding, atlas, subdivision, views, lighting strategy) and hold at least two distinct
// levels, in the order the groups first appear; each labelled by the columns that tell
// the series apart (mode and budget when there is one series or nothing else differs).
std::vector<PlotSeries> level_series(const std::vector<Row>& rows);

}  // namespace trillium::sweep
