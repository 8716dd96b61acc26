// maxload: the desktop app. Opens the scene given on the command line, or the bundled paper
// scene. Without a display, run it under xvfb-run or with QT_QPA_PLATFORM=offscreen.

#include "MainWindow.h"

#include <QApplication>
#include <QDir>
#include <QFileInfo>

int main(int argc, char** argv) {
    QApplication app(argc, argv);
    QApplication::setApplicationName("MaxLoad");
    QApplication::setOrganizationName("MaxLoad");
    QApplication::setApplicationVersion(MAXLOAD_VERSION);
    maxload::MainWindow w;
    QString scene = argc > 1 ? QString::fromLocal8Bit(argv[1]) : QString();
    if (scene.isEmpty()) {
        const QDir bin(QCoreApplication::applicationDirPath());
        for (const char* rel : {"../share/maxload/scenes/puma_tracked.json",
                                "../../scenes/puma_tracked.json", "../scenes/puma_tracked.json"})
            if (QFileInfo::exists(bin.filePath(rel))) {
                scene = bin.filePath(rel);
                break;
            }
    }
    if (!scene.isEmpty()) w.openScene(scene);
    w.show();
    return app.exec();
}
