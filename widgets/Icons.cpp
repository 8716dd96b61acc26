#include "Icons.h"

namespace maxload {

namespace {
struct IconName {
    const char* theme;    ///< the freedesktop icon naming specification's name
    const char* resource; ///< resources/maxload.qrc
};

IconName iconName(ActionIcon which) {
    switch (which) {
    case ActionIcon::Run:
        return {"media-playback-start", ":/icons/run.svg"};
    case ActionIcon::Cancel:
        return {"process-stop", ":/icons/cancel.svg"};
    case ActionIcon::Step:
        return {"media-skip-forward", ":/icons/step.svg"};
    case ActionIcon::Open:
        return {"document-open", ":/icons/open.svg"};
    case ActionIcon::Save:
        return {"document-save", ":/icons/save.svg"};
    case ActionIcon::Export:
        return {"document-export", ":/icons/export.svg"};
    }
    return {"", ""};
}
} // namespace

QIcon actionIcon(ActionIcon which) {
    const IconName n = iconName(which);
    return QIcon::fromTheme(QString::fromLatin1(n.theme), QIcon(QString::fromLatin1(n.resource)));
}

QIcon appIcon() {
    return QIcon(QStringLiteral(":/icons/maxload.svg"));
}

} // namespace maxload
