// The annotation page (issue 15, "Annotation"): paint faces with a brush (its size in mm) or a
// lasso, fill a region up to its ridges, erase; choose the label class and the scar number;
// every label in its colour with a legend; undo and redo every edit (the document's
// QUndoStack, across saves too); save into the catalogue as a new version of the set.
#pragma once

#include <memory>

#include <QWidget>

class QButtonGroup;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QPushButton;
class QSpinBox;
class QToolButton;

namespace lithoscan::ui {

class AnnotationDocument;
class ArtifactLoader;
class CatalogueModel;
class MeshActor;
class VtkViewport;
struct MeshArrays;

class AnnotationPage : public QWidget {
    Q_OBJECT

public:
    enum class Tool { Rotate, Brush, Lasso, Fill, Erase };
    AnnotationPage(CatalogueModel& catalogue, QWidget* parent = nullptr);
    ~AnnotationPage() override;
    VtkViewport* viewport() const { return view_; }
    AnnotationDocument& document() { return *doc_; }
    qint64 artifactId() const { return id_; }
    void setTool(Tool tool);
    Tool tool() const { return tool_; }

public slots:
    void showArtifact(qint64 artifactId);
    bool save();
    // The tools at a widget pixel, as a click or a drag would use them (for the keyboard-free
    // test as well): brush or erase at `pixel`, fill from the face there, lasso with corners.
    bool paintAt(QPoint pixel, int stroke = 0);
    bool fillAt(QPoint pixel);
    void lasso(const std::vector<QPoint>& corners);

signals:
    void logMessage(const QString& line);
    void shown(qint64 artifactId);
    void saved(qint64 artifactId, int version);

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    std::int32_t currentLabel();
    void recolour();
    void refreshLegend();
    CatalogueModel& catalogue_;
    qint64 id_ = 0;
    int basedOn_ = 0;  // the set version being edited
    std::unique_ptr<AnnotationDocument> doc_;
    VtkViewport* view_;
    std::unique_ptr<MeshActor> mesh_;
    ArtifactLoader* loader_;
    Tool tool_ = Tool::Rotate;
    QButtonGroup* tools_;
    QDoubleSpinBox* brush_;
    QComboBox* class_;
    QSpinBox* scar_;
    QListWidget* legend_;
    QPushButton* save_;
    QLabel* title_;
    int stroke_ = 0;
    bool painting_ = false;
    std::vector<QPoint> lasso_;
};

}  // namespace lithoscan::ui
