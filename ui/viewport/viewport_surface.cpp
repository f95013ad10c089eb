// ViewportSurface: the native GL window of a VtkViewport (see viewport_surface.h).
#include "viewport/viewport_surface.h"

#include <cstdlib>

#include <QCoreApplication>
#include <QEvent>
#include <QExposeEvent>
#include <QGuiApplication>
#include <QWidget>
#include <QOpenGLContext>
#include <QPlatformSurfaceEvent>

#include <xcb/xcb.h>

#include "viewport/vtk_viewport.h"

namespace lithoscan::ui {
namespace {

// On X11, keys pass this window by and go to the main window. X delivers a key to the window
// under the pointer when that is inside the focused one, and Qt looks for shortcuts only in the
// window a key arrives in: with the pointer over a viewport, every shortcut (Ctrl+1..6, the
// annotation tools' letters, Undo) was lost (tried with xdotool). A window that does not select
// key events lets X hand them to its parent, where Qt treats them as in any widget.
void passKeysToParent(QWindow& window) {
    auto* x11 = qGuiApp->nativeInterface<QNativeInterface::QX11Application>();
    if (x11 == nullptr || x11->connection() == nullptr) return;
    xcb_connection_t* c = x11->connection();
    const auto id = static_cast<xcb_window_t>(window.winId());
    xcb_get_window_attributes_reply_t* attributes = xcb_get_window_attributes_reply(c, xcb_get_window_attributes(c, id), nullptr);
    if (attributes == nullptr) return;
    const std::uint32_t mask = attributes->your_event_mask & ~std::uint32_t{XCB_EVENT_MASK_KEY_PRESS | XCB_EVENT_MASK_KEY_RELEASE};
    std::free(attributes);
    xcb_change_window_attributes(c, id, XCB_CW_EVENT_MASK, &mask);
    xcb_flush(c);
}

}  // namespace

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

// An expose asks for a frame rather than drawing one: a page that appears exposes its window
// twice (mapped, then laid out), and two full frames in a row were one long stall.
void ViewportSurface::exposeEvent(QExposeEvent*) {
    if (isExposed()) requestUpdate();
}

bool ViewportSurface::event(QEvent* event) {
    switch (event->type()) {
        case QEvent::PlatformSurface:
            if (static_cast<QPlatformSurfaceEvent*>(event)->surfaceEventType() == QPlatformSurfaceEvent::SurfaceCreated)
                passKeysToParent(*this);
            return QWindow::event(event);
        case QEvent::UpdateRequest:
            paint();
            return true;
        case QEvent::MouseButtonPress:
        case QEvent::MouseButtonRelease:
        case QEvent::MouseButtonDblClick:
        case QEvent::MouseMove:
        case QEvent::Wheel:
        case QEvent::KeyPress:    // where the platform still sends keys here (not X11)
        case QEvent::KeyRelease:
        case QEvent::Enter:
        case QEvent::Leave:
            // The window covers the widget exactly, so positions need no mapping.
            if (event->type() == QEvent::MouseButtonPress) {
                // A click here must not take the keyboard from the main window: Qt found no
                // active window after a click on this one, and every shortcut was dead.
                owner_.window()->activateWindow();
                owner_.setFocus(Qt::MouseFocusReason);
            }
            QCoreApplication::sendEvent(&owner_, event);
            return true;
        default:
            return QWindow::event(event);
    }
}

}  // namespace lithoscan::ui
