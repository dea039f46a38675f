// The cycle's text and file outputs shared by burrow run (ROM) and burrow dem (DEM), so that the
// two engines' stage tables and time series have the same layout. Text output rounds every number
// to 4 significant figures; the summary JSON keeps full precision.
#pragma once

#include <string>

#include "common/cycle.h"
#include "common/scene.h"

namespace burrow::cli {

/// A number for a report line: 4 significant figures ("%.4g").
std::string Sig4(double v);
/// The stage table (one row per stage: end criterion, times, tip advance, ER_S, ER_T, forces, work),
/// then one line per distinct stage end that occurs, saying what it means (StageEndMeaning).
std::string StageTable(const RunSummary& r);
/// The works of eqs. (1)-(6) with their shares of W_tot.
std::string WorksText(const RunSummary& r);
/// The header of timeseries.csv (SI units in the column names).
inline constexpr const char* kTimeSeriesHeader =
    "t_s,cycle,stage,ER_S,ER_T,v_S_m_s,v_T_m_s,z_tip_m,z_shaft_m,F_S_r_N,F_Tcyl_r_N,Q_T_N,Q_S_N,F_x_N,W_tot_J\n";

/// Prints on stderr the warning of GravityNWarning when the scene's gravity was given as gravity.N
/// (not gravity.g or gravity.body) and looks like m/s2 was meant. Never refuses the scene.
void WarnAboutGravity(const LoadedScene& loaded);

}  // namespace burrow::cli
