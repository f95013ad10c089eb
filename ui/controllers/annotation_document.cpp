// The annotation document and its undoable edits (annotation_document.h).
#include "controllers/annotation_document.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <unordered_map>

#include <Eigen/Geometry>

namespace lithoscan::ui {

AnnotationDocument::AnnotationDocument(QObject* parent) : QObject(parent) {}

void AnnotationDocument::setMesh(std::vector<float> xyz, std::vector<std::uint32_t> triangles, std::vector<std::int32_t> labels,
                                 cat::Legend legend) {
    xyz_ = std::move(xyz);
    triangles_ = std::move(triangles);
    labels_ = std::move(labels);
    labels_.resize(faceCount(), 0);
    legend_ = std::move(legend);
    buildAdjacency();
    undo_.clear();
    emit meshChanged();
    emit legendChanged();
}

Eigen::Vector3f AnnotationDocument::centroid(std::uint32_t f) const {
    Eigen::Vector3f c = Eigen::Vector3f::Zero();
    for (int k = 0; k < 3; ++k) c += Eigen::Vector3f::Map(&xyz_[3 * std::size_t{triangles_[3 * std::size_t{f} + static_cast<std::size_t>(k)]}]);
    return c / 3.0f;
}

void AnnotationDocument::buildAdjacency() {
    const std::size_t n = faceCount();
    neighbours_.assign(3 * n, -1);
    normals_.resize(n);
    // Edges by their two vertices (smaller first); a third face on an edge (non-manifold) links
    // to none, so a fill stops there.
    std::unordered_map<std::uint64_t, std::int64_t> firstOnEdge;
    firstOnEdge.reserve(3 * n);
    for (std::size_t f = 0; f < n; ++f) {
        const std::uint32_t* t = &triangles_[3 * f];
        const Eigen::Vector3f a = Eigen::Vector3f::Map(&xyz_[3 * std::size_t{t[0]}]), b = Eigen::Vector3f::Map(&xyz_[3 * std::size_t{t[1]}]),
                              c = Eigen::Vector3f::Map(&xyz_[3 * std::size_t{t[2]}]);
        normals_[f] = (b - a).cross(c - a).normalized();
        for (int e = 0; e < 3; ++e) {
            std::uint32_t u = t[e], v = t[(e + 1) % 3];
            if (u > v) std::swap(u, v);
            const std::uint64_t key = (std::uint64_t{u} << 32) | v;
            const auto [it, fresh] = firstOnEdge.try_emplace(key, static_cast<std::int64_t>(3 * f + static_cast<std::size_t>(e)));
            if (fresh) continue;
            if (it->second < 0) continue;  // already paired: non-manifold
            const std::int64_t other = it->second;
            neighbours_[static_cast<std::size_t>(other)] = static_cast<std::int64_t>(f);
            neighbours_[3 * f + static_cast<std::size_t>(e)] = other / 3;
            it->second = -1;
        }
    }
}

std::int32_t AnnotationDocument::labelFor(cat::LabelClass cls, int scarNumber, int removalOrder) {
    const std::int32_t value = cls == cat::LabelClass::FlakeScar ? std::max(1, scarNumber) : kClassBase + static_cast<std::int32_t>(cls);
    if (cls == cat::LabelClass::None) return 0;
    if (!cat::findLabel(legend_, value)) {
        cat::LabelDef d;
        d.value = value;
        d.cls = cls;
        d.scarNumber = cls == cat::LabelClass::FlakeScar ? value : 0;
        d.removalOrder = removalOrder;
        d.colour = cls == cat::LabelClass::FlakeScar ? cat::scarColour(value) : cat::labelClassColour(cls);
        d.name = cls == cat::LabelClass::FlakeScar ? "scar " + std::to_string(value) : std::string(cat::labelClassTitle(cls));
        legend_.push_back(d);
        std::sort(legend_.begin(), legend_.end(), [](const cat::LabelDef& a, const cat::LabelDef& b) { return a.value < b.value; });
        emit legendChanged();
    }
    return value;
}

std::vector<std::uint32_t> AnnotationDocument::flood(std::uint32_t seed, const std::function<bool(std::uint32_t, std::uint32_t)>& crosses) const {
    std::vector<std::uint32_t> out;
    if (seed >= faceCount()) return out;
    std::vector<char> seen(faceCount(), 0);
    std::vector<std::uint32_t> stack{seed};
    seen[seed] = 1;
    while (!stack.empty()) {
        const std::uint32_t f = stack.back();
        stack.pop_back();
        out.push_back(f);
        for (int e = 0; e < 3; ++e) {
            const std::int64_t g = neighbours_[3 * std::size_t{f} + static_cast<std::size_t>(e)];
            if (g < 0 || seen[static_cast<std::size_t>(g)]) continue;
            if (!crosses(f, static_cast<std::uint32_t>(g))) continue;
            seen[static_cast<std::size_t>(g)] = 1;
            stack.push_back(static_cast<std::uint32_t>(g));
        }
    }
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<std::uint32_t> AnnotationDocument::brushFaces(std::uint32_t seed, const Eigen::Vector3f& centre, float radiusMm) const {
    const float r2 = radiusMm * radiusMm;
    return flood(seed, [&](std::uint32_t, std::uint32_t g) { return (centroid(g) - centre).squaredNorm() <= r2; });
}

std::vector<std::uint32_t> AnnotationDocument::fillFaces(std::uint32_t seed, double ridgeDegrees) const {
    const float cosLimit = static_cast<float>(std::cos(ridgeDegrees * M_PI / 180.0));
    // A ridge (an edge folded more than ridgeDegrees) stops the fill.
    return flood(seed, [&](std::uint32_t f, std::uint32_t g) { return normals_[f].dot(normals_[g]) >= cosLimit; });
}

void AnnotationDocument::paint(std::vector<std::uint32_t> faces, std::int32_t label, const QString& text, int stroke) {
    std::vector<std::uint32_t> changed;
    std::vector<std::int32_t> before;
    std::sort(faces.begin(), faces.end());
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
    for (std::uint32_t f : faces) {
        if (f >= faceCount()) continue;
        const std::int32_t old = labels_[f];
        if (old == label || old < 0) continue;  // unchanged, or a filled face
        changed.push_back(f);
        before.push_back(old);
    }
    if (changed.empty()) return;
    undo_.push(new LabelFacesCommand(*this, std::move(changed), std::move(before), label, text, stroke));
}

void AnnotationDocument::applyLabels(std::span<const std::uint32_t> faces, std::span<const std::int32_t> labels) {
    for (std::size_t i = 0; i < faces.size(); ++i) labels_[faces[i]] = labels.size() == 1 ? labels[0] : labels[i];
    emit labelsChanged(std::vector<std::uint32_t>(faces.begin(), faces.end()));
}

LabelFacesCommand::LabelFacesCommand(AnnotationDocument& doc, std::vector<std::uint32_t> faces, std::vector<std::int32_t> before,
                                     std::int32_t after, const QString& text, int stroke)
    : QUndoCommand(text), doc_(doc), faces_(std::move(faces)), before_(std::move(before)), after_(after), stroke_(stroke) {}

void LabelFacesCommand::undo() { doc_.applyLabels(faces_, before_); }

void LabelFacesCommand::redo() {
    const std::int32_t after[1] = {after_};
    doc_.applyLabels(faces_, after);
}

bool LabelFacesCommand::mergeWith(const QUndoCommand* other) {
    const auto* o = dynamic_cast<const LabelFacesCommand*>(other);
    if (!o || o->stroke_ != stroke_ || o->after_ != after_) return false;
    // The later part of the stroke touches faces this one has not (paint() left out faces
    // already so labelled), so its "before" labels are theirs.
    faces_.insert(faces_.end(), o->faces_.begin(), o->faces_.end());
    before_.insert(before_.end(), o->before_.begin(), o->before_.end());
    return true;
}

}  // namespace lithoscan::ui
