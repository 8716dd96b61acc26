#pragma once
// The iteration inspector's overlay: a trajectory an LP of the run produced or linearized about,
// drawn beside the result on the charts (ResultCharts::showIterates) and in 3D
// (RobotView::showIterates).

#include "transcription/Trajectory.h"

#include <QString>
#include <memory>

namespace maxload {

struct IterateOverlay {
    /// shared: the 3D view animates it after the run's reports are gone
    std::shared_ptr<const Trajectory> trajectory;
    QString name;          ///< "LP 3 (ascent, accepted)": the 3D view's info line
    QString label;         ///< "LP 3": the charts' legends (four to a narrow chart)
    bool rejected = false; ///< a candidate the ILP did not accept: drawn in its own colour
};

} // namespace maxload
