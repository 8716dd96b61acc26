#include "ChartExport.h"

#include <QApplication>

#include <QChartView>
#include <QCoreApplication>
#include <QFileDialog>
#include <QKeyEvent>
#include <QMenu>
#include <QPainter>
#include <QSvgGenerator>
#include <QValueAxis>
#include <QWheelEvent>
#include <cmath>

namespace maxload {

bool exportChartPng(QChartView* view, const QString& path) {
    const qreal scale = 2.0;
    QImage img(view->size() * scale, QImage::Format_ARGB32);
    img.setDevicePixelRatio(scale);
    img.fill(Qt::white);
    QPainter p(&img);
    p.setRenderHint(QPainter::Antialiasing);
    view->render(&p);
    p.end();
    return img.save(path, "PNG");
}

bool exportChartSvg(QChartView* view, const QString& path) {
    QSvgGenerator gen;
    gen.setFileName(path);
    gen.setSize(view->size());
    gen.setViewBox(QRect(QPoint(0, 0), view->size()));
    gen.setTitle(view->chart() ? view->chart()->title() : QString());
    gen.setDescription(QCoreApplication::translate("maxload", "MaxLoad chart"));
    QPainter p;
    if (!p.begin(&gen)) return false;
    view->render(&p);
    return p.end();
}

namespace {
// Wheel zooms about the centre, arrow keys pan, Home resets: QChartView has only the rubber band.
class ChartNavigation : public QObject {
public:
    explicit ChartNavigation(QChartView* v) : QObject(v), view_(v) {}
    bool eventFilter(QObject*, QEvent* e) override {
        QChart* c = view_->chart();
        if (!c) return false;
        if (e->type() == QEvent::Wheel) {
            const int d = static_cast<QWheelEvent*>(e)->angleDelta().y();
            c->zoom(d > 0 ? 1.25 : 0.8);
            return true;
        }
        if (e->type() == QEvent::KeyPress) {
            const int step = 20;
            switch (static_cast<QKeyEvent*>(e)->key()) {
            case Qt::Key_Left:
                c->scroll(-step, 0);
                return true;
            case Qt::Key_Right:
                c->scroll(step, 0);
                return true;
            case Qt::Key_Up:
                c->scroll(0, step);
                return true;
            case Qt::Key_Down:
                c->scroll(0, -step);
                return true;
            case Qt::Key_Home:
                c->zoomReset();
                return true;
            default:
                break;
            }
        }
        return false;
    }

private:
    QChartView* view_;
};
} // namespace

void installChartContextMenu(QChartView* view) {
    view->setFocusPolicy(Qt::StrongFocus);
    view->installEventFilter(new ChartNavigation(view));
    view->setContextMenuPolicy(Qt::CustomContextMenu);
    QObject::connect(view, &QWidget::customContextMenuRequested, view, [view](const QPoint& pos) {
        QMenu menu(view);
        auto* png = menu.addAction(QObject::tr("Export as PNG..."));
        auto* svg = menu.addAction(QObject::tr("Export as SVG..."));
        menu.addSeparator();
        auto* reset = menu.addAction(QObject::tr("Reset zoom"));
        QAction* chosen = menu.exec(view->mapToGlobal(pos));
        const QString base =
            view->chart() ? view->chart()->title().simplified().replace(' ', '_') : "chart";
        if (chosen == png) {
            const QString f = QFileDialog::getSaveFileName(view, QObject::tr("Export chart"),
                                                           base + ".png", "PNG (*.png)");
            if (!f.isEmpty()) exportChartPng(view, f);
        } else if (chosen == svg) {
            const QString f = QFileDialog::getSaveFileName(view, QObject::tr("Export chart"),
                                                           base + ".svg", "SVG (*.svg)");
            if (!f.isEmpty()) exportChartSvg(view, f);
        } else if (chosen == reset && view->chart()) {
            view->chart()->zoomReset();
        }
    });
}

bool darkPalette() {
    return QApplication::palette().color(QPalette::Window).lightness() < 128;
}

void followPalette(QChart* chart) {
    chart->setTheme(darkPalette() ? QChart::ChartThemeDark : QChart::ChartThemeLight);
}

namespace {
/// The largest of 1, 2 or 5 times a power of ten below about `x` (Heckbert's nice number,
/// Graphics Gems I, as Qt's QValueAxis::applyNiceNumbers rounds).
double niceStep(double x) {
    const double z = std::pow(10.0, std::floor(std::log10(x))), q = x / z;
    return (q < 1.5 ? 1.0 : q < 3.0 ? 2.0 : q < 7.0 ? 5.0 : 10.0) * z;
}
} // namespace

/// Ticks at the multiples of a round step (1, 2 or 5 times a power of ten; about five over the
/// range) wherever the range goes: fitted to the data, set by hand, zoomed. The range itself is
/// kept (the data's own ends, not rounded out).
void keepRoundTicks(QValueAxis* a) {
    auto round = [a](qreal lo, qreal hi) {
        if (!(hi > lo) || !std::isfinite(hi - lo)) return;
        const double step = niceStep((hi - lo) / 5.0);
        a->setTickType(QValueAxis::TicksDynamic);
        a->setTickAnchor(0.0);
        a->setTickInterval(step);
        const int decimals = std::max(0, int(-std::floor(std::log10(step) + 1e-9)));
        a->setLabelFormat(QStringLiteral("%.%1f").arg(decimals));
    };
    QObject::connect(a, &QValueAxis::rangeChanged, a, round);
    round(a->min(), a->max());
}

} // namespace maxload
