// maxload: the desktop app. Opens the scene given on the command line, or the bundled default
// scene (from share/maxload/scenes, else the copy compiled into the app). Without a display, run it
// under xvfb-run or with QT_QPA_PLATFORM=offscreen and --no-3d.
//
// Usage: maxload [--no-3d] [--check-examples] [SCENE]
//   --no-3d            no Qt 3D robot view (it needs OpenGL: e.g. over a remote X connection
//                      without GLX)
//   --check-examples   open each example from File > Open example, print what each shows before
//                      a solve, and exit: 0 if every one opened (packaging/test-clean-install.sh)

#include "MainWindow.h"

#include <QAction>
#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QFileInfo>
#include <QTextStream>

namespace {
/// The bundled default scene, installed (share/maxload/scenes) or in the source tree.
QString bundledScene() {
    const QDir bin(QCoreApplication::applicationDirPath());
    for (const char* rel : {"../share/maxload/scenes/puma_tracked.json",
                            "../../scenes/puma_tracked.json", "../scenes/puma_tracked.json"})
        if (QFileInfo::exists(bin.filePath(rel))) return bin.filePath(rel);
    return {};
}

/// The installed app's own check: each entry of File > Open example is triggered as a user
/// would, and must load its compiled-in scene with no error and show the initial trajectory
/// before a solve (its capacity, or why it has none). One line per example on stdout, the
/// failures on stderr.
int checkExamples(maxload::MainWindow& w) {
    QTextStream out(stdout), err(stderr);
    const QList<QAction*> actions = w.exampleActions();
    int failures = actions.isEmpty() ? 1 : 0;
    if (actions.isEmpty()) err << "no examples in File > Open example\n";
    for (QAction* a : actions) {
        a->trigger();
        const QString summary = w.summaryText();
        QString initial;
        for (const QString& line : summary.split('\n'))
            if (line.startsWith("Initial trajectory")) initial = line;
        const bool ok = w.lastError().isEmpty() && w.scenario() &&
                        QString::fromStdString(w.scenario()->name) == a->text() &&
                        !initial.isEmpty();
        if (ok)
            out << w.windowTitle().section("[*]", 0, 0) << " (" << a->text() << "): " << initial
                << "\n";
        else
            err << "example \"" << a->text()
                << "\" did not open: " << (w.lastError().isEmpty() ? summary : w.lastError())
                << "\n";
        failures += !ok;
    }
    out.flush();
    return failures == 0 ? 0 : 1;
}
} // namespace

int main(int argc, char** argv) {
    QApplication app(argc, argv);
    QApplication::setApplicationName("MaxLoad");
    QApplication::setOrganizationName("MaxLoad");
    QApplication::setApplicationVersion(MAXLOAD_VERSION);
    QGuiApplication::setDesktopFileName("org.maxload.MaxLoad"); // the icon and name on Wayland
    QCommandLineParser parser;
    parser.setApplicationDescription(
        QApplication::translate("main", "The heaviest load a mobile manipulator can carry "
                                        "between two points, and the trajectory that carries it."));
    parser.addHelpOption();
    parser.addVersionOption();
    const QCommandLineOption noRobotView(
        "no-3d", QApplication::translate("main", "No Qt 3D robot view (it needs OpenGL)."));
    const QCommandLineOption check(
        "check-examples",
        QApplication::translate("main", "Open each bundled example from the menu, print what it "
                                        "shows, and exit (0 if every one opened)."));
    parser.addOption(noRobotView);
    parser.addOption(check);
    parser.addPositionalArgument(
        "scene", QApplication::translate("main", "The scene file to open (JSON)."), "[SCENE]");
    parser.process(app);
    maxload::MainWindowOptions options;
    options.robotView = !parser.isSet(noRobotView);
    options.confirmDiscard = !parser.isSet(check);
    maxload::MainWindow w(options);
    if (parser.isSet(check)) return checkExamples(w);
    const QStringList args = parser.positionalArguments();
    const QString scene = args.isEmpty() ? bundledScene() : args.front();
    if (!scene.isEmpty())
        w.openScene(scene);
    else // no scene on disk (an app copied without its share folder): the compiled-in one
        w.openExample(":/examples/puma_tracked.json");
    w.show();
    return app.exec();
}
