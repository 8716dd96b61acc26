// maxload: the desktop app. Opens the scene given on the command line, or the bundled default
// scene (from share/maxload/scenes, else the copy compiled into the app). Without a display, run it
// under xvfb-run or with QT_QPA_PLATFORM=offscreen and --no-3d; --help and --version need none.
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
#include <QCoreApplication>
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

/// What the command line asks for.
struct Arguments {
    bool robotView = true, checkExamples = false;
    QString scene;
};

void setIdentity() {
    QCoreApplication::setApplicationName("MaxLoad");
    QCoreApplication::setOrganizationName("MaxLoad");
    QCoreApplication::setApplicationVersion(MAXLOAD_VERSION);
}

/// The command line, read before any window system is asked for: --help, --version and a bad
/// option are answered (and the process ends) without a display.
Arguments parseArguments(int argc, char** argv) {
    QCoreApplication app(argc, argv);
    setIdentity();
    QCommandLineParser parser;
    parser.setApplicationDescription(
        QCoreApplication::translate("main", "The heaviest load a mobile manipulator can carry "
                                            "between two points, and the trajectory that "
                                            "carries it."));
    parser.addHelpOption();
    parser.addVersionOption();
    const QCommandLineOption noRobotView(
        "no-3d", QCoreApplication::translate("main", "No Qt 3D robot view (it needs OpenGL)."));
    const QCommandLineOption check(
        "check-examples",
        QCoreApplication::translate("main", "Open each bundled example from the menu, print what "
                                            "it shows, and exit (0 if every one opened)."));
    parser.addOption(noRobotView);
    parser.addOption(check);
    parser.addPositionalArgument(
        "scene", QCoreApplication::translate("main", "The scene file to open (JSON)."), "[SCENE]");
    parser.process(app);
    Arguments a;
    a.robotView = !parser.isSet(noRobotView);
    a.checkExamples = parser.isSet(check);
    if (!parser.positionalArguments().isEmpty()) a.scene = parser.positionalArguments().front();
    return a;
}

/// Whether a window system can be asked for: a platform chosen (QT_QPA_PLATFORM), or an X or a
/// Wayland display named. Without one, Qt's xcb plugin would abort the process (status 134).
bool haveDisplay() {
    for (const char* var : {"QT_QPA_PLATFORM", "DISPLAY", "WAYLAND_DISPLAY"})
        if (!qEnvironmentVariableIsEmpty(var)) return true;
    return false;
}
} // namespace

int main(int argc, char** argv) {
    const Arguments args = parseArguments(argc, argv);
    if (!haveDisplay()) {
        QTextStream(stderr)
            << "maxload: no display (neither DISPLAY nor WAYLAND_DISPLAY is set). Start it under "
               "a virtual one, xvfb-run -a maxload, or offscreen, QT_QPA_PLATFORM=offscreen "
               "maxload --no-3d; maxload-cli solves a scene without any.\n";
        return 2;
    }
    QApplication app(argc, argv);
    setIdentity();
    QGuiApplication::setDesktopFileName("org.maxload.MaxLoad"); // the icon and name on Wayland
    maxload::MainWindowOptions options;
    options.robotView = args.robotView;
    options.confirmDiscard = !args.checkExamples;
    maxload::MainWindow w(options);
    if (args.checkExamples) return checkExamples(w);
    const QString scene = args.scene.isEmpty() ? bundledScene() : args.scene;
    if (!scene.isEmpty())
        w.openScene(scene);
    else // no scene on disk (an app copied without its share folder): the compiled-in one
        w.openExample(":/examples/puma_tracked.json");
    w.show();
    return app.exec();
}
