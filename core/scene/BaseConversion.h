#pragma once
// A scene document's base changed to another kind, as the app's Base editor offers it
// (docs/scene-format.md, "Changing the base's kind"): a rail's slide becomes a differential
// drive's pose joints x_b, y_b, phi_b (the carriage's body the chassis) or the reverse, with
// what else the change needs to leave a valid scene (one more or one fewer redundancy function,
// the seed, the wheels' or the rail's motor, the stability polygon). Each step that is not
// a pure renaming is said in `notes`, so the user knows what to check.

#include "scene/SceneLoader.h"

#include <string>
#include <vector>

namespace maxload {

struct BaseConversion {
    Json doc;                       ///< the converted scene, valid (scenarioFromJson accepts it)
    std::vector<std::string> notes; ///< what was changed beyond the base's joints, in words
};

/// A rail of one slide put on a differential drive. The slide's body becomes the chassis, the
/// joints it carried ride on phi_b, the drive gets starting values (docs/scene-format.md), and a
/// redundancy function holds the arm's first free revolute joint at its seed (J_a gains the
/// row J_c, so the arm needs one more prescribed coordinate). Throws ScenarioError naming the
/// field when the document is not a valid scene, is not on a one-slide rail (or the slide
/// has an origin, a rotation or carries what the drive cannot), or the result would not be
/// valid (the core's message).
BaseConversion toDifferentialDrive(const Json& doc);

/// A differential drive put on a rail along world x: x_b stays (the chassis its body, with the
/// straight-line equivalent of the two wheel motors: K1 = 2 K1_w / r, K2 = 2 K2_w / r^2),
/// y_b and phi_b go, the redundancy function that held a constant value is removed (J_a loses
/// J_c), and a stability section keeps the contacts' hull as its polygon. Throws ScenarioError
/// as toDifferentialDrive does.
BaseConversion toRail(const Json& doc);

} // namespace maxload
