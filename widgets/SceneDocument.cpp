#include "SceneDocument.h"

#include <algorithm>
#include <cmath>

namespace maxload {

const Json* jsonAt(const Json& j, std::initializer_list<const char*> keys) {
    const Json* v = &j;
    for (const char* k : keys) {
        if (!v->is_object() || !v->contains(k)) return nullptr;
        v = &(*v)[k];
    }
    return v;
}

QString jsonText(const Json* v) {
    if (!v || v->is_null()) return {};
    return v->is_string() ? QString::fromStdString(v->get<std::string>())
                          : QString::fromStdString(v->dump());
}

QString fieldText(const Json& v) {
    if (v.is_number()) return QString::number(v.get<double>(), 'g', 10);
    return jsonText(&v);
}

namespace {
/// Euclidean norm of a JSON array of numbers (0 for anything else; the loader validates).
double norm(const Json* v) {
    double s = 0;
    if (v && v->is_array())
        for (const auto& c : *v) s += c.is_number() ? c.get<double>() * c.get<double>() : 0.0;
    return std::sqrt(s);
}
} // namespace

double linkLength(const Json& doc, const Json& joint) {
    const Json name = joint.value("name", Json());
    double len = 0.0;
    if (const Json* joints = jsonAt(doc, {"joints"}); joints && joints->is_array())
        for (const auto& other : *joints)
            if (other.is_object() && other.value("parent", Json()) == name)
                len = std::max(len, norm(jsonAt(other, {"origin"})));
    if (const Json* tool = jsonAt(doc, {"tool"});
        tool && tool->is_object() && tool->value("joint", Json()) == name)
        len = std::max(len, norm(jsonAt(*tool, {"point"})));
    return len;
}

} // namespace maxload
