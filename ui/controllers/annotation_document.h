// AnnotationDocument: an artifact's mesh with its per-face labels being annotated (issue 15,
// "Annotation"; the lithic analyst's flake scars, ridges, cortex, retouch, percussion, breaks:
// core/catalogue/labels.h). Every edit is a QUndoCommand on the document's QUndoStack, so undo
// and redo reach every edit, also across saves (a save marks the stack clean; it never clears
// it). The tools' face selection is geometry and lives here, not in the widgets:
//   - brush: the faces connected to the one under the cursor whose centroids lie within the
//     brush radius (mm) of the point hit, so a brush never jumps across a thin blade's edge;
//   - fill: the faces reached from one without crossing a ridge, an edge whose dihedral angle
//     exceeds ridgeDegrees (a scar's border on a knapped surface is such a ridge);
//   - lasso: the faces whose centroids project inside a polygon (the page projects them).
// Erasing paints label 0. Faces that hole filling added (label -1) are never painted.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include <QObject>
#include <QUndoCommand>
#include <QUndoStack>

#include <Eigen/Core>

#include "catalogue/labels.h"

namespace lithoscan::ui {

class AnnotationDocument : public QObject {
    Q_OBJECT

public:
    explicit AnnotationDocument(QObject* parent = nullptr);

    // A new mesh to annotate: xyz per vertex, vertex triples, a label per face (or none: all 0).
    // Clears the undo stack (a new document).
    void setMesh(std::vector<float> xyz, std::vector<std::uint32_t> triangles, std::vector<std::int32_t> labels, cat::Legend legend);

    std::size_t faceCount() const noexcept { return triangles_.size() / 3; }
    const std::vector<float>& positions() const noexcept { return xyz_; }
    const std::vector<std::uint32_t>& triangles() const noexcept { return triangles_; }
    const std::vector<std::int32_t>& labels() const noexcept { return labels_; }
    const cat::Legend& legend() const noexcept { return legend_; }
    Eigen::Vector3f centroid(std::uint32_t face) const;

    // The label value of a class (flake scars: their number, 1..; the other classes have values
    // of their own above kClassBase), adding its legend entry when it is new.
    static constexpr std::int32_t kClassBase = 1000;
    std::int32_t labelFor(cat::LabelClass cls, int scarNumber = 0, int removalOrder = 0);

    // Face selections for the tools (see the header comment).
    std::vector<std::uint32_t> brushFaces(std::uint32_t seed, const Eigen::Vector3f& centre, float radiusMm) const;
    std::vector<std::uint32_t> fillFaces(std::uint32_t seed, double ridgeDegrees = 35.0) const;

    // Labels `faces` with `label` as one undoable edit. `stroke` > 0 merges the edit with the
    // previous one of the same stroke (a brush drag is one undo step). Faces already so
    // labelled, and filled faces, are left out; nothing at all: no command.
    void paint(std::vector<std::uint32_t> faces, std::int32_t label, const QString& text, int stroke = 0);

    QUndoStack* undoStack() noexcept { return &undo_; }
    bool modified() const { return !undo_.isClean(); }
    void markSaved() { undo_.setClean(); }

    // For the commands: sets labels without a command, and says which faces changed.
    void applyLabels(std::span<const std::uint32_t> faces, std::span<const std::int32_t> labels);

signals:
    void labelsChanged(const std::vector<std::uint32_t>& faces);  // recolour these
    void meshChanged();                                          // a new mesh: show it
    void legendChanged();

private:
    void buildAdjacency();
    // The faces reached from `seed` across edges to neighbours g of f for which crosses(f, g).
    std::vector<std::uint32_t> flood(std::uint32_t seed, const std::function<bool(std::uint32_t, std::uint32_t)>& crosses) const;

    std::vector<float> xyz_;
    std::vector<std::uint32_t> triangles_;
    std::vector<std::int32_t> labels_;
    cat::Legend legend_;
    std::vector<std::int64_t> neighbours_;  // 3 per face: the face across each edge, -1 on a border
    std::vector<Eigen::Vector3f> normals_;
    QUndoStack undo_;
};

// One labelling edit: the faces, their labels before, the label after.
class LabelFacesCommand : public QUndoCommand {
public:
    LabelFacesCommand(AnnotationDocument& doc, std::vector<std::uint32_t> faces, std::vector<std::int32_t> before, std::int32_t after,
                      const QString& text, int stroke);
    void undo() override;
    void redo() override;
    int id() const override { return stroke_ > 0 ? 1 : -1; }
    bool mergeWith(const QUndoCommand* other) override;

private:
    AnnotationDocument& doc_;
    std::vector<std::uint32_t> faces_;
    std::vector<std::int32_t> before_;
    std::int32_t after_;
    int stroke_;
};

}  // namespace lithoscan::ui
