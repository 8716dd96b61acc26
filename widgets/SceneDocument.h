#pragma once
// Reading values out of the scene document for display, the same way in every editor: a value
// by its keys, its text, and a link's length (the offset to its child joint or the tool point).

#include "scene/SceneLoader.h"

#include <QString>
#include <initializer_list>

namespace maxload {

/// The value under `keys` in j (objects only), or null if a key is missing.
const Json* jsonAt(const Json& j, std::initializer_list<const char*> keys);
/// A value as the document has it: a string as it is, anything else as JSON; empty if missing.
QString jsonText(const Json* v);
/// A value for an input field: a number to 10 significant digits, a string (an expression) as
/// it is, anything else as JSON; empty if null.
QString fieldText(const Json& v);
/// The length of joint `joint`'s link in the document `doc`: the longest offset to a child
/// joint's origin or to the tool point it carries, m (0 without either).
double linkLength(const Json& doc, const Json& joint);

} // namespace maxload
