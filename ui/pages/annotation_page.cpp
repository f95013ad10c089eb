// The annotation page (annotation_page.h).
#include "pages/annotation_page.h"

#include <QAction>
#include <QButtonGroup>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QMouseEvent>
#include <QPainter>
#include <QPolygon>
#include <QPushButton>
#include <QSpinBox>
#include <QToolButton>
#include <QVBoxLayout>

#include "base/error.h"
#include "catalogue/catalogue.h"
#include "controllers/annotation_document.h"
#include "controllers/catalogue_model.h"
#include "controllers/mesh_arrays.h"
#include "pages/artifact_view.h"
#include "pages/colours.h"
#include "pages/oblique_view.h"
#include "pages/page_layout.h"
#include "viewport/mesh_actor.h"
#include "viewport/vtk_viewport.h"

namespace lithoscan::ui {

namespace {
constexpr const char* kSet = "scars";
const cat::LabelClass kClasses[] = {cat::LabelClass::FlakeScar, cat::LabelClass::Ridge,   cat::LabelClass::Cortex, cat::LabelClass::Retouch,
                                    cat::LabelClass::Percussion, cat::LabelClass::Break, cat::LabelClass::Other};
}  // namespace

AnnotationPage::AnnotationPage(CatalogueModel& catalogue, QWidget* parent)
    : QWidget(parent), catalogue_(catalogue), doc_(std::make_unique<AnnotationDocument>()) {
    setObjectName(QStringLiteral("annotationPage"));
    view_ = new VtkViewport(this);
    view_->setObjectName(QStringLiteral("annotationViewport"));
    view_->setBackground(QColor(52, 58, 66));
    view_->installEventFilter(this);
    mesh_ = std::make_unique<MeshActor>();
    view_->add(*mesh_);
    loader_ = new ArtifactLoader(this);

    title_ = new QLabel(tr("No artifact: open one from the Catalogue or Inspection page."), this);
    title_->setObjectName(QStringLiteral("annotationTitle"));
    auto* toolBox = new QGroupBox(tr("Tool"), this);
    tools_ = new QButtonGroup(this);
    auto* toolRow = new QHBoxLayout(toolBox);
    const std::tuple<Tool, const char*, const char*, Qt::Key, const char*> tools[] = {
        {Tool::Rotate, QT_TRANSLATE_NOOP("AnnotationPage", "Rotate"), "toolRotate", Qt::Key_R, QT_TRANSLATE_NOOP("AnnotationPage", "Turn and zoom the view (R)")},
        {Tool::Brush, QT_TRANSLATE_NOOP("AnnotationPage", "Brush"), "toolBrush", Qt::Key_B, QT_TRANSLATE_NOOP("AnnotationPage", "Paint faces under the brush (B)")},
        {Tool::Lasso, QT_TRANSLATE_NOOP("AnnotationPage", "Lasso"), "toolLasso", Qt::Key_L, QT_TRANSLATE_NOOP("AnnotationPage", "Paint the visible faces inside a drawn outline (L)")},
        {Tool::Fill, QT_TRANSLATE_NOOP("AnnotationPage", "Fill"), "toolFill", Qt::Key_F, QT_TRANSLATE_NOOP("AnnotationPage", "Paint a region up to its ridges (F)")},
        {Tool::Erase, QT_TRANSLATE_NOOP("AnnotationPage", "Erase"), "toolErase", Qt::Key_E, QT_TRANSLATE_NOOP("AnnotationPage", "Take labels off under the brush (E)")}};
    for (const auto& [tool, text, name, key, tip] : tools) {
        auto* b = new QToolButton(toolBox);
        b->setText(tr(text));
        b->setObjectName(QLatin1String(name));
        b->setCheckable(true);
        b->setShortcut(QKeySequence(key));
        b->setToolTip(tr(tip));
        tools_->addButton(b, static_cast<int>(tool));
        toolRow->addWidget(b);
    }
    tools_->button(static_cast<int>(Tool::Rotate))->setChecked(true);

    auto* labelBox = new QGroupBox(tr("Label"), this);
    auto* form = new QFormLayout(labelBox);
    class_ = new QComboBox(labelBox);
    class_->setObjectName(QStringLiteral("labelClass"));
    for (cat::LabelClass c : kClasses) class_->addItem(tr(std::string(cat::labelClassTitle(c)).c_str()), static_cast<int>(c));
    scar_ = new QSpinBox(labelBox);
    scar_->setObjectName(QStringLiteral("scarNumber"));
    scar_->setRange(1, 999);
    scar_->setToolTip(tr("The flake scar's number (its order of removal can be set in the legend's record)"));
    brush_ = new QDoubleSpinBox(labelBox);
    brush_->setObjectName(QStringLiteral("brushSize"));
    brush_->setRange(0.2, 50);
    brush_->setValue(3);
    brush_->setSuffix(tr(" mm"));
    brush_->setToolTip(tr("The brush's radius on the surface"));
    form->addRow(tr("Class:"), class_);
    form->addRow(tr("Scar number:"), scar_);
    form->addRow(tr("Brush radius:"), brush_);

    legend_ = new QListWidget(this);
    legend_->setObjectName(QStringLiteral("legend"));
    legend_->setToolTip(tr("The labels of this artifact; choose one to paint with it"));
    auto* undo = new QToolButton(this);
    undo->setObjectName(QStringLiteral("undo"));
    undo->setDefaultAction(doc_->undoStack()->createUndoAction(this, tr("Undo")));
    undo->defaultAction()->setShortcut(QKeySequence::Undo);
    auto* redo = new QToolButton(this);
    redo->setObjectName(QStringLiteral("redo"));
    redo->setDefaultAction(doc_->undoStack()->createRedoAction(this, tr("Redo")));
    redo->defaultAction()->setShortcut(QKeySequence::Redo);
    addAction(undo->defaultAction());
    addAction(redo->defaultAction());
    save_ = new QPushButton(tr("&Save annotations"), this);
    save_->setObjectName(QStringLiteral("saveAnnotations"));
    save_->setToolTip(tr("Store the labels as a new version of the set \"scars\" (earlier versions stay)"));
    auto* history = new QHBoxLayout;
    history->addWidget(undo);
    history->addWidget(redo);
    history->addStretch();
    history->addWidget(save_);

    auto* side = new QWidget(this);
    auto* sideLayout = new QVBoxLayout(side);
    sideLayout->addWidget(title_);
    sideLayout->addWidget(toolBox);
    sideLayout->addWidget(labelBox);
    sideLayout->addWidget(new QLabel(tr("Legend:"), side));
    sideLayout->addWidget(legend_, 1);
    sideLayout->addLayout(history);
    side->setMaximumWidth(400);
    placeSideBySide(*this, view_, side, view_);

    connect(tools_, &QButtonGroup::idClicked, this, [this](int id) { setTool(static_cast<Tool>(id)); });
    connect(doc_.get(), &AnnotationDocument::labelsChanged, this, &AnnotationPage::recolour);
    connect(doc_.get(), &AnnotationDocument::legendChanged, this, &AnnotationPage::refreshLegend);
    connect(save_, &QPushButton::clicked, this, &AnnotationPage::save);
    connect(legend_, &QListWidget::itemClicked, this, [this](QListWidgetItem* item) {
        const std::int32_t v = item->data(Qt::UserRole).toInt();
        if (const cat::LabelDef* d = cat::findLabel(doc_->legend(), v)) {
            class_->setCurrentIndex(class_->findData(static_cast<int>(d->cls)));
            if (d->cls == cat::LabelClass::FlakeScar) scar_->setValue(d->scarNumber);
        }
    });
    connect(loader_, &ArtifactLoader::loaded, this, [this](qint64 id, std::shared_ptr<const MeshArrays> mesh, std::shared_ptr<const MeshStats>) {
        if (id != id_) return;
        std::vector<std::int32_t> labels = mesh->labels;
        cat::Legend legend = cat::defaultLegend(labels);
        basedOn_ = 0;
        if (cat::Catalogue* c = catalogue_.catalogue()) {
            try {
                const auto sets = c->annotationSets(id);
                if (std::find(sets.begin(), sets.end(), kSet) != sets.end()) {
                    const cat::AnnotationSet s = c->loadAnnotations(id, kSet);
                    if (!s.legend.empty()) legend = s.legend;
                    const auto versions = c->annotationVersions(id, kSet);
                    if (!versions.empty()) basedOn_ = versions.back().version;
                }
            } catch (const Error& e) {
                emit logMessage(tr("The saved annotations cannot be read: %1").arg(QString::fromStdString(e.what())));
            }
        }
        doc_->setMesh(mesh->xyz, mesh->triangles, std::move(labels), std::move(legend));
        mesh_->setMesh(doc_->positions(), doc_->triangles(), {}, {});
        recolour();
        obliqueView(*view_);
        emit shown(id);
    });
    connect(loader_, &ArtifactLoader::failed, this, [this](const QString& m) { emit logMessage(tr("Cannot annotate: %1").arg(m)); });
}

AnnotationPage::~AnnotationPage() { view_->remove(*mesh_); }

void AnnotationPage::setTool(Tool tool) {
    tool_ = tool;
    if (auto* b = tools_->button(static_cast<int>(tool))) b->setChecked(true);
    view_->setCursor(tool == Tool::Rotate ? Qt::ArrowCursor : Qt::CrossCursor);
}

void AnnotationPage::showArtifact(qint64 artifactId) {
    if (doc_->modified() && artifactId != id_) emit logMessage(tr("The unsaved labels of the previous artifact were left."));
    id_ = artifactId;
    const int row = catalogue_.rowOf(artifactId);
    title_->setText(row >= 0 ? QString::fromStdString(catalogue_.artifact(row).meta.inventory) : QString());
    loader_->load(catalogue_.location(), artifactId);
}

std::int32_t AnnotationPage::currentLabel() {
    if (tool_ == Tool::Erase) return 0;
    const auto cls = static_cast<cat::LabelClass>(class_->currentData().toInt());
    return doc_->labelFor(cls, scar_->value());
}

void AnnotationPage::recolour() {
    mesh_->setFaceLabels(doc_->labels(), labelColours(doc_->legend(), doc_->labels()));
    view_->render();
}

void AnnotationPage::refreshLegend() {
    legend_->clear();
    for (const cat::LabelDef& d : doc_->legend()) {
        QPixmap swatch(14, 14);
        swatch.fill(toQColor(d.colour));
        auto* item = new QListWidgetItem(QIcon(swatch), QString::fromStdString(d.name.empty() ? std::string(cat::labelClassTitle(d.cls)) : d.name));
        item->setData(Qt::UserRole, d.value);
        legend_->addItem(item);
    }
}

bool AnnotationPage::paintAt(QPoint pixel, int stroke) {
    const auto hit = view_->pickFace(pixel);
    if (!hit) return false;
    const Eigen::Vector3f centre(static_cast<float>(hit->position[0]), static_cast<float>(hit->position[1]), static_cast<float>(hit->position[2]));
    auto faces = doc_->brushFaces(static_cast<std::uint32_t>(hit->id), centre, static_cast<float>(brush_->value()));
    doc_->paint(std::move(faces), currentLabel(), tool_ == Tool::Erase ? tr("Erase") : tr("Brush"), stroke);
    return true;
}

bool AnnotationPage::fillAt(QPoint pixel) {
    const auto hit = view_->pickFace(pixel);
    if (!hit) return false;
    doc_->paint(doc_->fillFaces(static_cast<std::uint32_t>(hit->id)), currentLabel(), tr("Fill"));
    return true;
}

void AnnotationPage::lasso(const std::vector<QPoint>& corners) {
    if (corners.size() < 3) return;
    QPolygon polygon;
    for (const QPoint& p : corners) polygon << p;
    const auto dir = view_->cameraDirection();
    const Eigen::Vector3f towards(static_cast<float>(dir[0]), static_cast<float>(dir[1]), static_cast<float>(dir[2]));
    std::vector<std::uint32_t> faces;
    const auto& xyz = doc_->positions();
    const auto& tri = doc_->triangles();
    for (std::uint32_t f = 0; f < doc_->faceCount(); ++f) {
        const Eigen::Vector3f a = Eigen::Vector3f::Map(&xyz[3 * std::size_t{tri[3 * f]}]), b = Eigen::Vector3f::Map(&xyz[3 * std::size_t{tri[3 * f + 1]}]),
                              c = Eigen::Vector3f::Map(&xyz[3 * std::size_t{tri[3 * f + 2]}]);
        if ((b - a).cross(c - a).dot(towards) >= 0) continue;  // facing away: not seen
        const Eigen::Vector3f m = doc_->centroid(f);
        const auto w = view_->worldToWidget({m.x(), m.y(), m.z()});
        if (polygon.containsPoint(QPoint(static_cast<int>(w[0]), static_cast<int>(w[1])), Qt::OddEvenFill)) faces.push_back(f);
    }
    doc_->paint(std::move(faces), currentLabel(), tr("Lasso"));
}

bool AnnotationPage::eventFilter(QObject* watched, QEvent* event) {
    if (watched != view_ || tool_ == Tool::Rotate) return QWidget::eventFilter(watched, event);
    auto* me = dynamic_cast<QMouseEvent*>(event);
    if (!me) return false;
    const bool left = me->button() == Qt::LeftButton || (me->buttons() & Qt::LeftButton);
    if (!left) return false;  // the other buttons still turn and zoom the view
    const QPoint pixel = me->position().toPoint();
    switch (event->type()) {
        case QEvent::MouseButtonPress:
            painting_ = true;
            ++stroke_;
            lasso_.clear();
            if (tool_ == Tool::Brush || tool_ == Tool::Erase) paintAt(pixel, stroke_);
            else if (tool_ == Tool::Fill) fillAt(pixel);
            else lasso_.push_back(pixel);
            return true;
        case QEvent::MouseMove:
            if (!painting_) return true;
            if (tool_ == Tool::Brush || tool_ == Tool::Erase) paintAt(pixel, stroke_);
            else if (tool_ == Tool::Lasso) lasso_.push_back(pixel);
            return true;
        case QEvent::MouseButtonRelease:
            painting_ = false;
            if (tool_ == Tool::Lasso) lasso(lasso_);
            lasso_.clear();
            return true;
        default: return false;
    }
}

bool AnnotationPage::save() {
    cat::Catalogue* c = catalogue_.catalogue();
    if (!c || !id_ || doc_->faceCount() == 0) return false;
    try {
        cat::AnnotationSet set;
        set.name = kSet;
        set.faceLabels = doc_->labels();
        set.legend = doc_->legend();
        const cat::AnnotationVersionInfo v = c->saveAnnotations(id_, set, {}, basedOn_);
        basedOn_ = v.version;
        doc_->markSaved();
        emit logMessage(tr("Annotations saved as version %1 of the set \"scars\" (%L2 faces labelled).").arg(v.version).arg(v.labelledFaces));
        emit saved(id_, v.version);
        return true;
    } catch (const Error& e) {
        emit logMessage(tr("The annotations were not saved: %1").arg(QString::fromStdString(e.what())));
        return false;
    }
}

}  // namespace lithoscan::ui
