// VtkViewport's input: Qt's mouse, wheel and key events handed to the VTK interactor (in
// device pixels, y up), whose style moves the camera and asks for a repaint.
#include <cmath>

#include <QKeyEvent>
#include <QMouseEvent>
#include <QWheelEvent>

#include "viewport/viewport_impl.h"

namespace lithoscan::ui {
namespace {

void setPosition(VtkViewport::Impl& d, QPointF pos, Qt::KeyboardModifiers mods, int repeat = 0) {
    auto* iren = d.interactor.Get();
    iren->SetEventInformationFlipY(static_cast<int>(std::lround(pos.x() * d.dpr)), static_cast<int>(std::lround(pos.y() * d.dpr)),
                                   (mods & Qt::ControlModifier) ? 1 : 0, (mods & Qt::ShiftModifier) ? 1 : 0, 0, repeat);
    iren->SetAltKey((mods & Qt::AltModifier) ? 1 : 0);
}

// The key and modifiers of a key event for the interactor; returns the key's ASCII character
// (0 for anything else, which VTK's styles ignore).
char setKey(VtkViewport::Impl& d, const QKeyEvent* event) {
    const QString text = event->text();
    const char key = text.size() == 1 && text[0].unicode() < 128 ? static_cast<char>(text[0].unicode()) : 0;
    const Qt::KeyboardModifiers mods = event->modifiers();
    auto* iren = d.interactor.Get();
    iren->SetKeyEventInformation((mods & Qt::ControlModifier) ? 1 : 0, (mods & Qt::ShiftModifier) ? 1 : 0, key,
                                 event->isAutoRepeat() ? 1 : 0, nullptr);
    iren->SetAltKey((mods & Qt::AltModifier) ? 1 : 0);
    return key;
}

void press(vtkRenderWindowInteractor* iren, Qt::MouseButton button) {
    switch (button) {
        case Qt::LeftButton: iren->LeftButtonPressEvent(); break;
        case Qt::MiddleButton: iren->MiddleButtonPressEvent(); break;
        case Qt::RightButton: iren->RightButtonPressEvent(); break;
        default: break;
    }
}

}  // namespace

void VtkViewport::mousePressEvent(QMouseEvent* event) {
    setPosition(*d_, event->position(), event->modifiers());
    press(d_->interactor, event->button());
    event->accept();
}

void VtkViewport::mouseDoubleClickEvent(QMouseEvent* event) {
    setPosition(*d_, event->position(), event->modifiers(), 1);
    press(d_->interactor, event->button());
    event->accept();
}

void VtkViewport::mouseReleaseEvent(QMouseEvent* event) {
    setPosition(*d_, event->position(), event->modifiers());
    auto* iren = d_->interactor.Get();
    switch (event->button()) {
        case Qt::LeftButton: iren->LeftButtonReleaseEvent(); break;
        case Qt::MiddleButton: iren->MiddleButtonReleaseEvent(); break;
        case Qt::RightButton: iren->RightButtonReleaseEvent(); break;
        default: break;
    }
    event->accept();
}

void VtkViewport::mouseMoveEvent(QMouseEvent* event) {
    setPosition(*d_, event->position(), event->modifiers());
    d_->interactor->MouseMoveEvent();
    event->accept();
}

void VtkViewport::wheelEvent(QWheelEvent* event) {
    setPosition(*d_, event->position(), event->modifiers());
    const int delta = event->angleDelta().y();
    if (delta > 0)
        d_->interactor->MouseWheelForwardEvent();
    else if (delta < 0)
        d_->interactor->MouseWheelBackwardEvent();
    event->accept();
}

void VtkViewport::keyPressEvent(QKeyEvent* event) {
    const char key = setKey(*d_, event);
    d_->interactor->KeyPressEvent();
    if (key != 0) d_->interactor->CharEvent();
    QWidget::keyPressEvent(event);  // unhandled here: let the window's shortcuts see it
}

void VtkViewport::keyReleaseEvent(QKeyEvent* event) {
    setKey(*d_, event);
    d_->interactor->KeyReleaseEvent();
    QWidget::keyReleaseEvent(event);
}

void VtkViewport::enterEvent(QEnterEvent* event) {
    setPosition(*d_, event->position(), event->modifiers());
    d_->interactor->EnterEvent();
    QWidget::enterEvent(event);
}

void VtkViewport::leaveEvent(QEvent* event) {
    d_->interactor->LeaveEvent();
    QWidget::leaveEvent(event);
}

}  // namespace lithoscan::ui
