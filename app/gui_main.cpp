// maxload: the desktop app. Opens the scene given on the command line, or the bundled default
// scene (from share/maxload/scenes, else the copy compiled into the app). Without a display, run it
// under xvfb-run or with QT_QPA_PLATFORM=offscreen and --no-3d.
//
// Usage: maxload [--no-3d] [SCENE]
//   --no-3d   no Qt 3D robot view (it needs OpenGL: e.g. over a remote X connection without GLX)

#include "MainWindow.h"

#include <QApplication>
#include <QDir>
#include <QFileInfo>

namespace {
/// The bundled default scene, installed (share/maxload/scenes) or in the source tree.
QString bundledScene() {
    const QDir bin(QCoreApplication::applicationDirPath());
    for (const char* rel : {"../share/maxload/scenes/puma_tracked.json",
                            "../../scenes/puma_tracked.json", "../scenes/puma_tracked.json"})
        if (QFileInfo::exists(bin.filePath(rel))) return bin.filePath(rel);
    return {};
}
} // namespace

int main(int argc, char** argv) {
    QApplication app(argc, argv);
    QApplication::setApplicationName("MaxLoad");
    QApplication::setOrganizationName("MaxLoad");
    QApplication::setApplicationVersion(MAXLOAD_VERSION);
    QGuiApplication::setDesktopFileName("org.maxload.MaxLoad"); // the icon and name on Wayland
    QStringList args = QApplication::arguments().mid(1);
    maxload::MainWindowOptions options;
    options.robotView = args.removeAll("--no-3d") == 0;
    maxload::MainWindow w(options);
    const QString scene = args.isEmpty() ? bundledScene() : args.front();
    if (!scene.isEmpty())
        w.openScene(scene);
    else // no scene on disk (an app copied without its share folder): the compiled-in one
        w.openExample(":/examples/puma_tracked.json");
    w.show();
    return app.exec();
}
