#pragma once
// File > Export animation: the 3D view's animation for slides, frame by frame as the view
// renders it (Qt 3D's render capture), as frame_00000.png ... at a chosen frame rate, and as
// animation.mp4 where ffmpeg is installed (found on PATH, never required; without it the video
// is skipped and the message says so). Runs on the GUI thread between frames (the view renders
// there), shows progress and can be cancelled; the view's instant is put back at the end.

#include <QObject>
#include <QString>

class QProcess;
class QTimer;

namespace maxload {

class RobotView;

class AnimationExport : public QObject {
    Q_OBJECT
public:
    /// `fps` frames per second of motion time, 1 to 120.
    AnimationExport(RobotView* view, QString folder, double fps, QObject* parent = nullptr);
    /// Starts; false (and `error()` says why) for a bad rate, no trajectory or a folder that
    /// cannot be made.
    bool start();
    void cancel();
    QString error() const { return error_; }
    /// The frames: floor(T fps) + 1, at t = k / fps (the last at T or before it).
    int frameCount() const { return frames_; }
    double frameTime(int k) const;
    QString framePath(int k) const;
    /// ffmpeg's path on PATH, or empty.
    static QString ffmpeg();

signals:
    void progress(int done, int total);
    /// ok: every frame written (and the video, or why not) in `message`.
    void finished(bool ok, const QString& message);

private:
    void next();
    void capture(int k, int attempt);
    void frameCaptured(int k, const QImage& image);
    void makeVideo();
    void finish(bool ok, const QString& message);
    RobotView* view_;
    QString folder_, error_;
    double fps_, duration_ = 0.0, timeBefore_ = 0.0;
    int frames_ = 0, done_ = 0;
    bool cancelled_ = false, running_ = false;
    QTimer* watchdog_;
    QProcess* ffmpeg_ = nullptr;
};

} // namespace maxload
