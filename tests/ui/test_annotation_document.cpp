// AnnotationDocument (issue 15, "Annotation"): the face selections of the brush and the fill
// and the undoable label edits, on meshes whose right answer is known by construction:
//   - a flat grid of 1 mm squares: the brush takes exactly the faces whose centroids lie within
//     its radius, and never those of a second sheet lying 0.4 mm away (not connected: a thin
//     blade's other face);
//   - a sheet folded at 90 degrees (a floor and a wall sharing one edge): the fill from the
//     floor takes the floor's faces and stops at the fold; with a ridge angle above 90 degrees it
//     crosses;
//   - paint, undo and redo give back the exact labels, a brush stroke is one undo step, filled
//     faces (label -1) are never painted, undo goes on across a save, labelFor adds the legend
//     entries with the class colours.
#include <QSignalSpy>
#include <QTest>

#include <algorithm>
#include <cmath>

#include "controllers/annotation_document.h"

using namespace lithoscan;
using namespace lithoscan::ui;

namespace {

struct Mesh {
    std::vector<float> xyz;
    std::vector<std::uint32_t> triangles;
};

// A grid of nx x ny squares of 1 mm from (x0, y0) at height z, two triangles a square (faces
// 2 (j nx + i) and 2 (j nx + i) + 1), appended to `m`.
void addGrid(Mesh& m, int nx, int ny, float x0, float y0, float z) {
    const auto base = static_cast<std::uint32_t>(m.xyz.size() / 3);
    for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i) m.xyz.insert(m.xyz.end(), {x0 + static_cast<float>(i), y0 + static_cast<float>(j), z});
    auto v = [&](int i, int j) { return base + static_cast<std::uint32_t>(j * (nx + 1) + i); };
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            m.triangles.insert(m.triangles.end(), {v(i, j), v(i + 1, j), v(i + 1, j + 1)});
            m.triangles.insert(m.triangles.end(), {v(i, j), v(i + 1, j + 1), v(i, j + 1)});
        }
}

// A sheet folded along x = floorWidth: columns 0..floorWidth lie on the floor (z = 0), the
// others go up the wall (x = floorWidth). The floor's faces come first: 2 * floorWidth * depth.
Mesh foldedSheet(int floorWidth, int wallHeight, int depth) {
    Mesh m;
    const int nu = floorWidth + wallHeight;
    for (int j = 0; j <= depth; ++j)
        for (int i = 0; i <= nu; ++i) {
            const float u = static_cast<float>(i), y = static_cast<float>(j);
            if (i <= floorWidth) m.xyz.insert(m.xyz.end(), {u, y, 0.0f});
            else m.xyz.insert(m.xyz.end(), {static_cast<float>(floorWidth), y, u - static_cast<float>(floorWidth)});
        }
    auto v = [&](int i, int j) { return static_cast<std::uint32_t>(j * (nu + 1) + i); };
    // Column by column, so that the floor's faces are the first ones.
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < depth; ++j) {
            m.triangles.insert(m.triangles.end(), {v(i, j), v(i + 1, j), v(i + 1, j + 1)});
            m.triangles.insert(m.triangles.end(), {v(i, j), v(i + 1, j + 1), v(i, j + 1)});
        }
    return m;
}

std::vector<std::uint32_t> range(std::uint32_t from, std::uint32_t to) {
    std::vector<std::uint32_t> out;
    for (std::uint32_t f = from; f < to; ++f) out.push_back(f);
    return out;
}

}  // namespace

class TestAnnotationDocument : public QObject {
    Q_OBJECT

private slots:
    void brushTakesTheFacesWithinItsRadiusAndConnectedOnly() {
        Mesh m;
        addGrid(m, 10, 10, 0, 0, 0);          // faces 0..199
        addGrid(m, 10, 10, 10.4f, 0, 0);      // a second sheet 0.4 mm to the right: not connected
        AnnotationDocument doc;
        doc.setMesh(m.xyz, m.triangles, {}, {});
        QCOMPARE(doc.faceCount(), std::size_t{400});

        // Near the right edge of the first sheet, a radius that reaches well into the second.
        const std::uint32_t seed = 2 * (5 * 10 + 9);  // square (9, 5)
        const Eigen::Vector3f centre = doc.centroid(seed);
        const float radius = 2.5f;
        const auto got = doc.brushFaces(seed, centre, radius);

        std::vector<std::uint32_t> expected;
        for (std::uint32_t f = 0; f < 200; ++f)
            if ((doc.centroid(f) - centre).norm() <= radius) expected.push_back(f);
        QVERIFY(expected.size() > 20);
        QCOMPARE(got, expected);
        std::size_t reachable = 0;  // faces of the second sheet within the radius: left alone
        for (std::uint32_t f = 200; f < 400; ++f) reachable += (doc.centroid(f) - centre).norm() <= radius;
        QVERIFY(reachable > 5);

        // A tiny radius: the face under the cursor only; a seed out of range: nothing.
        QCOMPARE(doc.brushFaces(seed, centre, 0.01f), std::vector<std::uint32_t>{seed});
        QVERIFY(doc.brushFaces(4000, centre, radius).empty());
    }

    void fillStopsAtARidge() {
        const int floorWidth = 4, wallHeight = 3, depth = 5;
        const Mesh m = foldedSheet(floorWidth, wallHeight, depth);
        AnnotationDocument doc;
        doc.setMesh(m.xyz, m.triangles, {}, {});
        const auto floorFaces = static_cast<std::uint32_t>(2 * floorWidth * depth);
        const auto allFaces = static_cast<std::uint32_t>(doc.faceCount());
        QCOMPARE(allFaces, static_cast<std::uint32_t>(2 * (floorWidth + wallHeight) * depth));

        QCOMPARE(doc.fillFaces(3), range(0, floorFaces));                    // from the floor: the floor
        QCOMPARE(doc.fillFaces(allFaces - 1), range(floorFaces, allFaces));  // from the wall: the wall
        QCOMPARE(doc.fillFaces(3, 100.0), range(0, allFaces));               // a 90 degree fold is no 100 degree ridge
    }

    void paintUndoRedoRestoreTheExactLabels() {
        Mesh m;
        addGrid(m, 6, 6, 0, 0, 0);  // 72 faces
        std::vector<std::int32_t> initial(72, 0);
        for (std::uint32_t f = 10; f < 20; ++f) initial[f] = 3;  // an earlier scar
        AnnotationDocument doc;
        doc.setMesh(m.xyz, m.triangles, initial, {});
        QSignalSpy changed(&doc, &AnnotationDocument::labelsChanged);

        doc.paint(range(5, 15), 7, QStringLiteral("scar 7"));
        std::vector<std::int32_t> after1 = initial;
        for (std::uint32_t f = 5; f < 15; ++f) after1[f] = 7;
        QCOMPARE(doc.labels(), after1);
        QCOMPARE(changed.count(), 1);
        QCOMPARE(changed.takeFirst().at(0).value<std::vector<std::uint32_t>>(), range(5, 15));

        doc.paint(range(12, 30), 0, QStringLiteral("erase"));  // erasing paints 0
        std::vector<std::int32_t> after2 = after1;
        for (std::uint32_t f = 12; f < 30; ++f) after2[f] = 0;
        QCOMPARE(doc.labels(), after2);
        QCOMPARE(doc.undoStack()->count(), 2);

        doc.undoStack()->undo();
        QCOMPARE(doc.labels(), after1);
        doc.undoStack()->undo();
        QCOMPARE(doc.labels(), initial);  // the earlier scar's faces are 3 again, not 0
        QVERIFY(!doc.undoStack()->canUndo());
        doc.undoStack()->redo();
        QCOMPARE(doc.labels(), after1);
        doc.undoStack()->redo();
        QCOMPARE(doc.labels(), after2);

        // Painting what is already so labelled is no edit.
        doc.paint(range(12, 30), 0, QStringLiteral("erase"));
        QCOMPARE(doc.undoStack()->count(), 2);
    }

    void aBrushStrokeIsOneUndoStep() {
        Mesh m;
        addGrid(m, 6, 6, 0, 0, 0);
        std::vector<std::int32_t> initial(72, 0);
        initial[40] = 2;
        AnnotationDocument doc;
        doc.setMesh(m.xyz, m.triangles, initial, {});

        // One drag: overlapping dabs of the same stroke.
        doc.paint(range(30, 38), 5, QStringLiteral("brush"), 1);
        doc.paint(range(34, 42), 5, QStringLiteral("brush"), 1);
        doc.paint(range(40, 45), 5, QStringLiteral("brush"), 1);
        QCOMPARE(doc.undoStack()->count(), 1);
        std::vector<std::int32_t> stroke1 = initial;
        for (std::uint32_t f = 30; f < 45; ++f) stroke1[f] = 5;
        QCOMPARE(doc.labels(), stroke1);

        // The next drag is a step of its own.
        doc.paint(range(50, 55), 5, QStringLiteral("brush"), 2);
        QCOMPARE(doc.undoStack()->count(), 2);
        doc.undoStack()->undo();
        QCOMPARE(doc.labels(), stroke1);
        doc.undoStack()->undo();
        QCOMPARE(doc.labels(), initial);  // face 40 is scar 2 again
        doc.undoStack()->redo();
        QCOMPARE(doc.labels(), stroke1);
    }

    void filledFacesAreNeverPainted() {
        Mesh m;
        addGrid(m, 4, 4, 0, 0, 0);  // 32 faces
        std::vector<std::int32_t> initial(32, 0);
        for (std::uint32_t f = 0; f < 8; ++f) initial[f] = -1;  // hole filling made these
        AnnotationDocument doc;
        doc.setMesh(m.xyz, m.triangles, initial, {});

        doc.paint(range(0, 8), 4, QStringLiteral("scar 4"));
        QCOMPARE(doc.labels(), initial);
        QCOMPARE(doc.undoStack()->count(), 0);  // nothing to do: no command

        doc.paint(range(0, 16), 4, QStringLiteral("scar 4"));
        std::vector<std::int32_t> after = initial;
        for (std::uint32_t f = 8; f < 16; ++f) after[f] = 4;
        QCOMPARE(doc.labels(), after);
        doc.paint(range(0, 16), 0, QStringLiteral("erase"));
        for (std::uint32_t f = 0; f < 8; ++f) QCOMPARE(doc.labels()[f], -1);
        doc.undoStack()->undo();
        doc.undoStack()->undo();
        QCOMPARE(doc.labels(), initial);
    }

    void undoGoesOnAcrossASave() {
        Mesh m;
        addGrid(m, 4, 4, 0, 0, 0);
        AnnotationDocument doc;
        doc.setMesh(m.xyz, m.triangles, {}, {});
        const std::vector<std::int32_t> initial(32, 0);
        QVERIFY(!doc.modified());

        doc.paint(range(0, 4), 1, QStringLiteral("scar 1"));
        const std::vector<std::int32_t> saved = doc.labels();
        QVERIFY(doc.modified());
        doc.markSaved();
        QVERIFY(!doc.modified());

        doc.undoStack()->undo();  // behind the save
        QVERIFY(doc.modified());
        QCOMPARE(doc.labels(), initial);
        doc.undoStack()->redo();
        QVERIFY(!doc.modified());
        QCOMPARE(doc.labels(), saved);

        // A stroke that goes on after the save is not merged into the saved step.
        doc.markSaved();
        doc.paint(range(4, 8), 1, QStringLiteral("brush"), 9);
        doc.markSaved();
        doc.paint(range(8, 12), 1, QStringLiteral("brush"), 9);
        QVERIFY(doc.modified());
        doc.undoStack()->undo();
        QVERIFY(!doc.modified());
        for (std::uint32_t f = 4; f < 8; ++f) QCOMPARE(doc.labels()[f], 1);
        for (std::uint32_t f = 8; f < 12; ++f) QCOMPARE(doc.labels()[f], 0);

        // A new mesh is a new document: nothing to undo.
        doc.setMesh(m.xyz, m.triangles, {}, {});
        QVERIFY(!doc.undoStack()->canUndo());
        QVERIFY(!doc.modified());
    }

    void labelForAddsLegendEntriesWithTheClassColour() {
        Mesh m;
        addGrid(m, 2, 2, 0, 0, 0);
        AnnotationDocument doc;
        doc.setMesh(m.xyz, m.triangles, {}, {});
        QSignalSpy legend(&doc, &AnnotationDocument::legendChanged);

        QCOMPARE(doc.labelFor(cat::LabelClass::FlakeScar, 3, 2), 3);
        QCOMPARE(legend.count(), 1);
        const cat::LabelDef* scar = cat::findLabel(doc.legend(), 3);
        QVERIFY(scar);
        QCOMPARE(scar->cls, cat::LabelClass::FlakeScar);
        QCOMPARE(scar->scarNumber, 3);
        QCOMPARE(scar->removalOrder, 2);
        QCOMPARE(scar->colour, cat::scarColour(3));

        const std::int32_t cortex = doc.labelFor(cat::LabelClass::Cortex);
        QCOMPARE(cortex, AnnotationDocument::kClassBase + static_cast<std::int32_t>(cat::LabelClass::Cortex));
        const cat::LabelDef* c = cat::findLabel(doc.legend(), cortex);
        QVERIFY(c);
        QCOMPARE(c->colour, cat::labelClassColour(cat::LabelClass::Cortex));
        QCOMPARE(legend.count(), 2);

        // Asked again: the same value, no new entry.
        QCOMPARE(doc.labelFor(cat::LabelClass::FlakeScar, 3), 3);
        QCOMPARE(doc.labelFor(cat::LabelClass::Cortex), cortex);
        QCOMPARE(doc.legend().size(), std::size_t{2});
        QCOMPARE(legend.count(), 2);
        // None is label 0 and needs no entry; distinct classes get distinct values.
        QCOMPARE(doc.labelFor(cat::LabelClass::None), 0);
        QVERIFY(doc.labelFor(cat::LabelClass::Ridge) != cortex);
        QCOMPARE(doc.legend().size(), std::size_t{3});
        QVERIFY(std::is_sorted(doc.legend().begin(), doc.legend().end(),
                               [](const cat::LabelDef& a, const cat::LabelDef& b) { return a.value < b.value; }));
    }
};

QTEST_GUILESS_MAIN(TestAnnotationDocument)
#include "test_annotation_document.moc"
