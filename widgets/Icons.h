#pragma once
// The action icons: the desktop's icon theme where it has the freedesktop name, else the
// app's own (resources/icons, compiled in), so that every action has an icon on any desktop.

#include <QIcon>

namespace maxload {

enum class ActionIcon { Run, Cancel, Step, Open, Save, Export };

/// The icon of an action: QIcon::fromTheme(its freedesktop name) with the compiled-in SVG as
/// the fallback.
QIcon actionIcon(ActionIcon which);
/// The app's own icon (packaging/org.maxload.MaxLoad.svg, compiled in).
QIcon appIcon();

} // namespace maxload
