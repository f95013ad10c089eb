// The scan session page (issue 15, "Scan session"): the gantry's ports or the demo gantry,
// connect, calibrate on the spheres (residuals shown), the region on a map of the board, the
// pitch, start, pause, resume, stop, progress with the time left, and the four heads' points
// streaming into the viewport, coloured by head; after an alarm, Unlock ($X) and Home ($H) beside
// Resume (issue 16). The logic is ScanController's.
#pragma once

#include <array>
#include <memory>

#include <QWidget>

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QRadioButton;

namespace lithoscan::ui {

class BoardMap;
class PointStreamActor;
class ScanController;
class VtkViewport;

class ScanPage : public QWidget {
    Q_OBJECT

public:
    ScanPage(ScanController& controller, QWidget* parent = nullptr);
    ~ScanPage() override;
    VtkViewport* viewport() const { return view_; }
    void applySettings();  // the form into the controller's settings
    void setPorts(const QString& motion, const QString& sensors);

private:
    void refreshPorts();
    void updateButtons();
    ScanController& controller_;
    QRadioButton *demo_, *serial_;
    QComboBox *motion_, *sensors_;
    QPushButton *refresh_, *connect_, *unlock_, *home_, *calibrate_, *start_, *pause_, *resume_, *stop_;
    BoardMap* map_;
    QDoubleSpinBox* pitch_;
    QProgressBar* progress_;
    QLabel *timeLeft_, *residuals_, *state_, *points_;
    VtkViewport* view_;
    std::array<std::unique_ptr<PointStreamActor>, 4> heads_;
    bool cameraFitted_ = false;
};

}  // namespace lithoscan::ui
