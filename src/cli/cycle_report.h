// The cycle's text and file outputs shared by burrow run (ROM) and burrow dem (DEM), so that the
// two engines' stage tables and time series have the same layout.
#pragma once

#include <string>

#include "common/cycle.h"

namespace burrow::cli {

/// The stage table (one row per stage: end criterion, times, tip advance, ER_S, ER_T, forces, work).
std::string StageTable(const RunSummary& r);
/// The works of eqs. (1)-(6) with their shares of W_tot.
std::string WorksText(const RunSummary& r);
/// The header of timeseries.csv (SI units in the column names).
inline constexpr const char* kTimeSeriesHeader =
    "t_s,cycle,stage,ER_S,ER_T,v_S_m_s,v_T_m_s,z_tip_m,z_shaft_m,F_S_r_N,F_Tcyl_r_N,Q_T_N,Q_S_N,F_x_N,W_tot_J\n";

}  // namespace burrow::cli
