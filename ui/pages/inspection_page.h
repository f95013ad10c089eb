// The inspection page (issue 15, "Inspection"): an artifact's mesh, shaded, with its merged point
// cloud on demand and the faces that hole filling added highlighted; its metadata editable; its
// topology figures; a scale bar; the standard views and an orthographic projection; export in
// every catalogue format; a screenshot of the view.
#pragma once

#include <map>
#include <memory>
#include <string>

#include <QWidget>

class QCheckBox;
class QLabel;
class QLineEdit;
class QPushButton;
class vtkLegendScaleActor;

namespace lithoscan {
struct MeshStats;
}

namespace lithoscan::ui {

class ArtifactLoader;
class CatalogueModel;
class MeshActor;
class PointStreamActor;
class VtkViewport;
struct MeshArrays;

class InspectionPage : public QWidget {
    Q_OBJECT

public:
    InspectionPage(CatalogueModel& catalogue, QWidget* parent = nullptr);
    ~InspectionPage() override;
    VtkViewport* viewport() const { return view_; }
    qint64 artifactId() const { return id_; }

public slots:
    void showArtifact(qint64 artifactId);
    bool exportTo(const QString& path);      // format by extension; false: logMessage says why
    bool saveScreenshot(const QString& path);

signals:
    void logMessage(const QString& line);
    void annotateRequested(qint64 artifactId);
    void shown(qint64 artifactId);  // the mesh is on screen

private:
    void showMesh(std::shared_ptr<const MeshArrays> mesh, std::shared_ptr<const MeshStats> stats);
    void recolour();
    void showMetadata();
    void saveMetadata();
    CatalogueModel& catalogue_;
    qint64 id_ = 0;
    VtkViewport* view_;
    std::unique_ptr<MeshActor> mesh_;
    std::unique_ptr<PointStreamActor> cloud_;
    std::shared_ptr<const MeshArrays> arrays_;
    ArtifactLoader* loader_;
    QLabel *title_, *figures_;
    QCheckBox *ortho_, *points_, *filled_;
    std::map<std::string, QLineEdit*> fields_;
    QPushButton *saveMeta_, *export_, *screenshot_, *annotate_;
    vtkLegendScaleActor* scale_ = nullptr;
};

}  // namespace lithoscan::ui
