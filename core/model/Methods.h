#pragma once
// The named choices of method a scenario makes, as plain enums: the layers that carry them out
// (transcription/, lp/) include this, not the scenario.

namespace maxload {

/// The form of the ILP's LPs: sparse (states and controls as variables, the dynamics as rows)
/// or condensed (the states eliminated through the Euler recursion; dense rows).
enum class LpForm { Sparse, Condensed };
/// How continuous time becomes nodes (transcription/Transcription.h).
enum class Transcription { Euler, Trapezoidal };
/// The algorithm of an LP (lp/): lp_solve's simplex, the interior-point method of
/// lp/InteriorPoint.cpp, which is O(m) per LP on the ILP's time-staged LPs where the simplex is
/// O(m^2), or COIN-OR Clp's dual simplex (lp/ClpModel.cpp).
enum class LpMethod { Simplex, InteriorPoint, Clp };
/// The ILP's last step (ilp/Refinement.h): none, or Ipopt on the transcribed NLP from the
/// ILP's optimum to a KKT point.
enum class RefineMethod { None, Ipopt };

} // namespace maxload
