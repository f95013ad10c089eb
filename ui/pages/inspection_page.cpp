// The inspection page (inspection_page.h).
#include "pages/inspection_page.h"

#include <QCheckBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QVBoxLayout>

#include <vtkAxisActor2D.h>
#include <vtkLegendScaleActor.h>
#include <vtkTextProperty.h>

#include "base/error.h"
#include "catalogue/catalogue.h"
#include "catalogue/catalogue_transfer.h"
#include "catalogue/records.h"
#include "controllers/catalogue_model.h"
#include "controllers/mesh_arrays.h"
#include "pages/artifact_view.h"
#include "pages/colours.h"
#include "pages/oblique_view.h"
#include "pages/page_layout.h"
#include "viewport/mesh_actor.h"
#include "viewport/point_stream.h"
#include "viewport/vtk_viewport.h"

namespace lithoscan::ui {

namespace {

struct ViewButton {
    const char* text;
    const char* name;
    StandardView view;
    Qt::Key key;
};
constexpr ViewButton kViews[] = {{QT_TRANSLATE_NOOP("InspectionPage", "Front"), "viewFront", StandardView::Front, Qt::Key_1},
                                 {QT_TRANSLATE_NOOP("InspectionPage", "Back"), "viewBack", StandardView::Back, Qt::Key_2},
                                 {QT_TRANSLATE_NOOP("InspectionPage", "Left"), "viewLeft", StandardView::Left, Qt::Key_3},
                                 {QT_TRANSLATE_NOOP("InspectionPage", "Right"), "viewRight", StandardView::Right, Qt::Key_4},
                                 {QT_TRANSLATE_NOOP("InspectionPage", "Top"), "viewTop", StandardView::Top, Qt::Key_5},
                                 {QT_TRANSLATE_NOOP("InspectionPage", "Bottom"), "viewBottom", StandardView::Bottom, Qt::Key_6}};

}  // namespace

InspectionPage::InspectionPage(CatalogueModel& catalogue, QWidget* parent) : QWidget(parent), catalogue_(catalogue) {
    setObjectName(QStringLiteral("inspectionPage"));
    view_ = new VtkViewport(this);
    view_->setObjectName(QStringLiteral("inspectionViewport"));
    view_->setBackground(QColor(52, 58, 66));
    mesh_ = std::make_unique<MeshActor>();
    cloud_ = std::make_unique<PointStreamActor>();
    cloud_->setVisible(false);
    view_->add(*mesh_);
    view_->add(*cloud_);
    scale_ = vtkLegendScaleActor::New();
    scale_->AllAxesOff();
    scale_->BottomAxisVisibilityOn();
    scale_->LegendVisibilityOn();
    scale_->GetLegendLabelProperty()->SetColor(1, 1, 1);
    scale_->GetLegendTitleProperty()->SetColor(1, 1, 1);
    view_->addProp(scale_);
    loader_ = new ArtifactLoader(this);

    title_ = new QLabel(tr("No artifact: open one from the Catalogue page."), this);
    title_->setObjectName(QStringLiteral("inspectionTitle"));
    QFont big = title_->font();
    big.setPointSizeF(big.pointSizeF() * 1.3);
    big.setBold(true);
    title_->setFont(big);
    figures_ = new QLabel(this);
    figures_->setObjectName(QStringLiteral("meshFigures"));
    figures_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    figures_->setWordWrap(true);

    auto* viewsBox = new QGroupBox(tr("View"), this);
    auto* grid = new QGridLayout(viewsBox);
    int k = 0;
    for (const ViewButton& v : kViews) {
        auto* b = new QPushButton(tr(v.text), viewsBox);
        b->setObjectName(QLatin1String(v.name));
        b->setShortcut(QKeySequence(v.key));
        b->setToolTip(tr("Look from the %1 (%2)").arg(tr(v.text).toLower(), QKeySequence(v.key).toString()));
        connect(b, &QPushButton::clicked, this, [this, view = v.view] { view_->setStandardView(view); });
        grid->addWidget(b, k / 3, k % 3);
        ++k;
    }
    ortho_ = new QCheckBox(tr("Orthographic"), viewsBox);
    ortho_->setObjectName(QStringLiteral("orthographic"));
    ortho_->setToolTip(tr("Parallel projection: true proportions, as for a drawing (O)"));
    ortho_->setShortcut(QKeySequence(Qt::Key_O));
    points_ = new QCheckBox(tr("Point cloud"), viewsBox);
    points_->setObjectName(QStringLiteral("showPoints"));
    points_->setToolTip(tr("Show the merged points the mesh was made from"));
    filled_ = new QCheckBox(tr("Filled holes"), viewsBox);
    filled_->setObjectName(QStringLiteral("showFilled"));
    filled_->setChecked(true);
    filled_->setToolTip(tr("Show the faces that hole filling added in orange"));
    grid->addWidget(ortho_, 2, 0);
    grid->addWidget(points_, 2, 1);
    grid->addWidget(filled_, 2, 2);

    auto* metaBox = new QGroupBox(tr("Metadata"), this);
    auto* form = new QFormLayout(metaBox);
    const std::pair<const char*, const char*> fields[] = {
        {"inventory", QT_TRANSLATE_NOOP("InspectionPage", "Inventory number")}, {"collection", QT_TRANSLATE_NOOP("InspectionPage", "Collection")},
        {"site", QT_TRANSLATE_NOOP("InspectionPage", "Site")},                  {"context", QT_TRANSLATE_NOOP("InspectionPage", "Context / layer")},
        {"square", QT_TRANSLATE_NOOP("InspectionPage", "Square")},              {"material", QT_TRANSLATE_NOOP("InspectionPage", "Material")},
        {"class", QT_TRANSLATE_NOOP("InspectionPage", "Class / type")},         {"finder", QT_TRANSLATE_NOOP("InspectionPage", "Finder")},
        {"find_date", QT_TRANSLATE_NOOP("InspectionPage", "Find date")},        {"storage", QT_TRANSLATE_NOOP("InspectionPage", "Storage")},
        {"description", QT_TRANSLATE_NOOP("InspectionPage", "Description")},    {"notes", QT_TRANSLATE_NOOP("InspectionPage", "Notes")}};
    for (const auto& [key, label] : fields) {
        auto* edit = new QLineEdit(metaBox);
        edit->setObjectName(QStringLiteral("field_") + QLatin1String(key));
        form->addRow(tr(label) + QLatin1Char(':'), edit);
        fields_[key] = edit;
    }
    saveMeta_ = new QPushButton(tr("&Save metadata"), metaBox);
    saveMeta_->setObjectName(QStringLiteral("saveMetadata"));
    saveMeta_->setShortcut(QKeySequence::Save);
    form->addRow(saveMeta_);

    export_ = new QPushButton(tr("&Export..."), this);
    export_->setObjectName(QStringLiteral("exportArtifact"));
    export_->setToolTip(tr("Write the mesh with its labels: PLY, OBJ, STL, OFF, glTF (.glb), OM, or its record as JSON or CSV"));
    screenshot_ = new QPushButton(tr("Screens&hot..."), this);
    screenshot_->setObjectName(QStringLiteral("screenshot"));
    annotate_ = new QPushButton(tr("&Annotate"), this);
    annotate_->setObjectName(QStringLiteral("annotateArtifact"));
    annotate_->setToolTip(tr("Paint the flake scars of this artifact"));
    auto* actions = new QHBoxLayout;
    for (QPushButton* b : {export_, screenshot_, annotate_}) actions->addWidget(b);

    auto* side = new QWidget(this);
    auto* sideLayout = new QVBoxLayout(side);
    sideLayout->addWidget(title_);
    sideLayout->addWidget(figures_);
    sideLayout->addWidget(viewsBox);
    sideLayout->addWidget(metaBox);
    sideLayout->addLayout(actions);
    sideLayout->addStretch();
    auto* scroll = new QScrollArea(this);
    scroll->setWidget(side);
    scroll->setWidgetResizable(true);
    scroll->setMaximumWidth(430);
    placeSideBySide(*this, view_, scroll, view_);

    connect(ortho_, &QCheckBox::toggled, this, [this](bool on) {
        view_->setOrthographic(on);
        view_->render();
    });
    connect(filled_, &QCheckBox::toggled, this, &InspectionPage::recolour);
    connect(points_, &QCheckBox::toggled, this, [this](bool on) {
        if (on && cloud_->size() == 0 && catalogue_.catalogue() && id_) {
            try {
                const PointCloud pc = catalogue_.catalogue()->loadCloud(id_);
                std::vector<float> xyz;
                xyz.reserve(3 * pc.size());
                for (std::size_t i = 0; i < pc.size(); ++i) {
                    const Eigen::Vector3f p = pc.position(i);
                    xyz.push_back(p.x());
                    xyz.push_back(p.y());
                    xyz.push_back(p.z());
                }
                cloud_->append(xyz, Rgb{250, 250, 120});
                cloud_->settle();  // complete: a point budget thins it evenly
            } catch (const Error& e) {
                emit logMessage(tr("No point cloud: %1").arg(QString::fromStdString(e.what())));
            }
        }
        cloud_->setVisible(on);
        view_->render();
    });
    connect(saveMeta_, &QPushButton::clicked, this, &InspectionPage::saveMetadata);
    connect(export_, &QPushButton::clicked, this, [this] {
        if (!id_) return;
        const QString path = QFileDialog::getSaveFileName(this, tr("Export the artifact"), QString(),
                                                          tr("Meshes (*.ply *.obj *.stl *.off *.glb *.om);;Records (*.json *.csv)"));
        if (!path.isEmpty()) exportTo(path);
    });
    connect(screenshot_, &QPushButton::clicked, this, [this] {
        const QString path = QFileDialog::getSaveFileName(this, tr("Save a screenshot of the view"), QString(), tr("Images (*.png)"));
        if (!path.isEmpty()) saveScreenshot(path);
    });
    connect(annotate_, &QPushButton::clicked, this, [this] {
        if (id_) emit annotateRequested(id_);
    });
    connect(loader_, &ArtifactLoader::loaded, this, [this](qint64 id, std::shared_ptr<const MeshArrays> mesh, std::shared_ptr<const MeshStats> stats) {
        if (id == id_) showMesh(std::move(mesh), std::move(stats));
    });
    connect(loader_, &ArtifactLoader::failed, this, [this](const QString& m) { emit logMessage(tr("Cannot show the artifact: %1").arg(m)); });
}

InspectionPage::~InspectionPage() {
    view_->remove(*mesh_);
    view_->remove(*cloud_);
    view_->removeProp(scale_);
    scale_->Delete();
}

void InspectionPage::showArtifact(qint64 artifactId) {
    id_ = artifactId;
    cloud_->clear();
    points_->setChecked(false);
    showMetadata();
    loader_->load(catalogue_.location(), artifactId);
}

void InspectionPage::showMesh(std::shared_ptr<const MeshArrays> mesh, std::shared_ptr<const MeshStats> stats) {
    arrays_ = std::move(mesh);
    mesh_->setMesh(arrays_->xyz, arrays_->triangles, {}, {});
    recolour();
    std::size_t filled = 0;
    for (std::int32_t l : arrays_->labels) filled += l < 0;
    const int row = catalogue_.rowOf(id_);
    QString text;
    if (row >= 0 && catalogue_.artifact(row).currentMesh) {
        const cat::MeshInfo& m = *catalogue_.artifact(row).currentMesh;
        const auto& b = m.bounds;
        text = tr("Mesh version %1 (%2): %L3 vertices, %L4 triangles (%L5 added by hole filling).\n"
                  "Size %6 x %7 x %8 mm; area %L9 mm²; volume %10.")
                   .arg(m.version)
                   .arg(QString::fromStdString(m.source))
                   .arg(m.vertices)
                   .arg(m.faces)
                   .arg(filled)
                   .arg(b.max[0] - b.min[0], 0, 'f', 1)
                   .arg(b.max[1] - b.min[1], 0, 'f', 1)
                   .arg(b.max[2] - b.min[2], 0, 'f', 1)
                   .arg(m.area, 0, 'f', 0)
                   .arg(m.volume ? tr("%L1 mm³ (closed)").arg(*m.volume, 0, 'f', 0) : tr("none (the mesh is open)"));
    }
    if (stats) {
        text += QLatin1Char('\n') + tr("Topology: %n component(s), ", nullptr, static_cast<int>(stats->components)) +
                tr("%n hole(s) left", nullptr, static_cast<int>(stats->boundaryLoops)) +
                (stats->nonManifoldEdges ? tr(", %L1 non-manifold edges").arg(stats->nonManifoldEdges) : QString()) +
                (stats->degenerateFaces ? tr(", %L1 degenerate faces").arg(stats->degenerateFaces) : QString()) + QLatin1Char('.');
    }
    figures_->setText(text);
    obliqueView(*view_);
    emit shown(id_);
}

void InspectionPage::recolour() {
    if (!arrays_) return;
    std::vector<std::int32_t> shown(arrays_->labels.size(), 0);
    if (filled_->isChecked())
        for (std::size_t f = 0; f < shown.size(); ++f) shown[f] = arrays_->labels[f] < 0 ? -1 : 0;
    LabelColours colours;
    colours.fallback = Rgb{200, 190, 170};  // a stone's colour
    colours.colours[-1] = Rgb{255, 140, 0};
    colours.colours[0] = colours.fallback;
    mesh_->setFaceLabels(shown, colours);
    view_->render();
}

void InspectionPage::showMetadata() {
    const int row = catalogue_.rowOf(id_);
    if (row < 0) return;
    const cat::ArtifactRow& r = catalogue_.artifact(row);
    title_->setText(QString::fromStdString(r.meta.inventory));
    for (auto& [key, edit] : fields_) edit->setText(QString::fromStdString(cat::fieldValue(r.meta, key)));
}

void InspectionPage::saveMetadata() {
    const int row = catalogue_.rowOf(id_);
    if (row < 0) return;
    int saved = 0;
    for (auto& [key, edit] : fields_) {
        const std::string value = edit->text().trimmed().toStdString();
        if (value == cat::fieldValue(catalogue_.artifact(row).meta, key)) continue;
        if (!catalogue_.editField(row, key, value)) {
            emit logMessage(tr("Not saved: %1").arg(catalogue_.error()));
            return;
        }
        ++saved;
    }
    emit logMessage(saved ? tr("Metadata of %1 saved.").arg(QString::fromStdString(catalogue_.artifact(row).meta.inventory))
                          : tr("Nothing changed."));
    showMetadata();
}

bool InspectionPage::exportTo(const QString& path) {
    if (!catalogue_.catalogue() || !id_) return false;
    try {
        const auto files = cat::exportArtifact(*catalogue_.catalogue(), id_, path.toStdString());
        emit logMessage(tr("Exported: %1").arg(QString::fromStdString(files.empty() ? path.toStdString() : files.front().string())));
        return true;
    } catch (const Error& e) {
        emit logMessage(tr("Export failed: %1").arg(QString::fromStdString(e.what())));
        return false;
    }
}

bool InspectionPage::saveScreenshot(const QString& path) {
    const bool ok = view_->grab().save(path);
    emit logMessage(ok ? tr("Screenshot saved: %1").arg(path) : tr("The screenshot could not be written to %1").arg(path));
    return ok;
}

}  // namespace lithoscan::ui
