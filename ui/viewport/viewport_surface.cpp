// ViewportSurface: the native GL window of a VtkViewport (see viewport_surface.h).
#include "viewport/viewport_surface.h"

#include <QCoreApplication>
#include <QEvent>
#include <QExposeEvent>
#include <QOpenGLContext>

#include "viewport/vtk_viewport.h"

namespace lithoscan::ui {

ViewportSurface::ViewportSurface(VtkViewport& owner) : owner_(owner) {
    setSurfaceType(QSurface::OpenGLSurface);
    setFormat(QSurfaceFormat::defaultFormat());  // VtkViewport::setDefaultSurfaceFormat's
    setFlag(Qt::WindowDoesNotAcceptFocus);
}

void ViewportSurface::paint() {
    if (!isExposed()) return;
    QOpenGLContext* context = owner_.ensureContext();
    if (context == nullptr || !context->makeCurrent(this)) return;
    owner_.paintFrame(context->defaultFramebufferObject());
    context->swapBuffers(this);
}

void ViewportSurface::exposeEvent(QExposeEvent*) { paint(); }

bool ViewportSurface::event(QEvent* event) {
    switch (event->type()) {
        case QEvent::UpdateRequest:
            paint();
            return true;
        case QEvent::MouseButtonPress:
        case QEvent::MouseButtonRelease:
        case QEvent::MouseButtonDblClick:
        case QEvent::MouseMove:
        case QEvent::Wheel:
        case QEvent::KeyPress:
        case QEvent::KeyRelease:
        case QEvent::Enter:
        case QEvent::Leave:
            // The window covers the widget exactly, so positions need no mapping.
            if (event->type() == QEvent::MouseButtonPress) owner_.setFocus(Qt::MouseFocusReason);
            QCoreApplication::sendEvent(&owner_, event);
            return true;
        default:
            return QWindow::event(event);
    }
}

}  // namespace lithoscan::ui
