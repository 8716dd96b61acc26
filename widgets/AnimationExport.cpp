#include "AnimationExport.h"

#include "RobotView.h"

#include <QDir>
#include <QImage>
#include <QProcess>
#include <QStandardPaths>
#include <QTimer>
#include <Qt3DRender/QRenderCaptureReply>
#include <cmath>

namespace maxload {

namespace {
constexpr int kFrameTimeoutMs = 10000; ///< a capture not back by then: the view is not drawing
}

AnimationExport::AnimationExport(RobotView* view, QString folder, double fps, QObject* parent)
    : QObject(parent), view_(view), folder_(std::move(folder)), fps_(fps),
      watchdog_(new QTimer(this)) {
    watchdog_->setSingleShot(true);
    watchdog_->setInterval(kFrameTimeoutMs);
    connect(watchdog_, &QTimer::timeout, this, [this] {
        finish(false, tr("the 3D view drew no frame for %1 s (is it hidden or minimized?); "
                         "%2 of %3 frames written")
                          .arg(kFrameTimeoutMs / 1000)
                          .arg(done_)
                          .arg(frames_));
    });
}

QString AnimationExport::ffmpeg() {
    return QStandardPaths::findExecutable("ffmpeg");
}

double AnimationExport::frameTime(int k) const {
    return std::min(k / fps_, duration_);
}

QString AnimationExport::framePath(int k) const {
    return QDir(folder_).filePath(QString("frame_%1.png").arg(k, 5, 10, QChar('0')));
}

bool AnimationExport::start() {
    if (!(fps_ >= 1 && fps_ <= 120)) {
        error_ = tr("frame rate %1: give 1 to 120 frames per second").arg(fps_);
        return false;
    }
    if (!view_ || view_->duration() <= 0) {
        error_ = tr("no trajectory to animate: open a scene first");
        return false;
    }
    if (!QDir().mkpath(folder_)) {
        error_ = tr("cannot make the folder %1").arg(folder_);
        return false;
    }
    duration_ = view_->duration();
    frames_ = int(std::floor(duration_ * fps_ + 1e-9)) + 1;
    // a former export's frames and video go: a shorter one would leave its tail for ffmpeg
    QDir dir(folder_);
    for (const QString& f : dir.entryList({"frame_?????.png", "animation.mp4"}, QDir::Files))
        dir.remove(f);
    timeBefore_ = view_->time();
    view_->pause();
    done_ = 0;
    running_ = true;
    next();
    return true;
}

void AnimationExport::cancel() {
    cancelled_ = true;
    if (ffmpeg_) {
        ffmpeg_->kill();
        return;
    }
    // (now, not after the capture on its way)
    finish(false, tr("cancelled: %1 of %2 frames written").arg(done_).arg(frames_));
}

/// The next frame: the view at its instant, then the frame Qt 3D renders of it.
void AnimationExport::next() {
    if (!running_) return;
    if (cancelled_)
        return finish(false, tr("cancelled: %1 of %2 frames written").arg(done_).arg(frames_));
    if (done_ == frames_) return makeVideo();
    const int k = done_;
    view_->setTime(frameTime(k));
    capture(k, 0);
}

/// Frame k's capture; the first one may be of a frame already on its way when the pose
/// changed (Qt 3D syncs its scene a frame apart), so the second one is kept.
void AnimationExport::capture(int k, int attempt) {
    Qt3DRender::QRenderCaptureReply* reply = view_->captureFrame();
    if (!reply) return finish(false, tr("the 3D view has nothing to draw"));
    watchdog_->start();
    connect(reply, &Qt3DRender::QRenderCaptureReply::completed, this, [this, reply, k, attempt] {
        watchdog_->stop();
        reply->deleteLater();
        if (!running_) return;
        if (attempt == 0) return capture(k, 1);
        frameCaptured(k, reply->image());
    });
}

namespace {
/// Whether Qt 3D's captures arrive bottom row first: its RHI renderer reads an OpenGL
/// framebuffer back as OpenGL stores it (Qt 6.4 does not turn it over; Vulkan's is top-down).
/// OpenGL is its API on Linux unless QT3D_RHI_DEFAULT_API says otherwise.
bool capturesBottomUp() {
    const QByteArray api = qgetenv("QT3D_RHI_DEFAULT_API").toLower();
    return api.isEmpty() || api == "opengl" || api == "gl";
}
} // namespace

void AnimationExport::frameCaptured(int k, const QImage& captured) {
    if (!running_) return;
    const QImage image = capturesBottomUp() ? captured.mirrored() : captured;
    if (image.isNull() || !image.save(framePath(k)))
        return finish(false, tr("cannot write %1").arg(framePath(k)));
    done_ = k + 1;
    emit progress(done_, frames_);
    QTimer::singleShot(0, this, &AnimationExport::next);
}

/// animation.mp4 from the frames where ffmpeg is installed; else the frames alone, said so.
void AnimationExport::makeVideo() {
    const QString frames =
        tr("%1 frames at %2 per second in %3").arg(frames_).arg(fps_).arg(folder_);
    const QString tool = ffmpeg();
    if (tool.isEmpty())
        return finish(true, frames + tr("; the video was skipped: ffmpeg is not installed"));
    ffmpeg_ = new QProcess(this);
    ffmpeg_->setWorkingDirectory(folder_);
    connect(ffmpeg_, &QProcess::finished, this, [this, frames](int code, QProcess::ExitStatus st) {
        if (cancelled_) return finish(false, tr("cancelled while making the video; ") + frames);
        if (st != QProcess::NormalExit || code != 0)
            return finish(false, frames + tr("; ffmpeg failed (exit %1): %2")
                                              .arg(code)
                                              .arg(QString::fromLocal8Bit(
                                                  ffmpeg_->readAllStandardError().right(300))));
        finish(true, frames + tr(", and animation.mp4"));
    });
    connect(ffmpeg_, &QProcess::errorOccurred, this, [this, frames](QProcess::ProcessError e) {
        if (e == QProcess::FailedToStart)
            finish(false, frames + tr("; ffmpeg did not start: %1").arg(ffmpeg_->errorString()));
    });
    // (even sizes: H.264 in yuv420p needs them)
    ffmpeg_->start(tool, {"-y", "-loglevel", "error", "-framerate", QString::number(fps_), "-i",
                          "frame_%05d.png", "-vf", "scale=trunc(iw/2)*2:trunc(ih/2)*2", "-pix_fmt",
                          "yuv420p", "animation.mp4"});
}

void AnimationExport::finish(bool ok, const QString& message) {
    if (!running_) return;
    running_ = false;
    watchdog_->stop();
    view_->setTime(timeBefore_);
    emit finished(ok, message);
}

} // namespace maxload
