#pragma once
// The versions of the libraries the engine is built with, for Help > About and bug reports.

#include <string>
#include <utility>
#include <vector>

namespace maxload {

/// (name, version) of each library core links: Eigen, lp_solve, COIN-OR Clp, Bullet,
/// nlohmann-json; the versions are those compiled in (lp_solve's as its library reports it).
std::vector<std::pair<std::string, std::string>> engineLibraries();

} // namespace maxload
