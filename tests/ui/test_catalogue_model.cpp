// CatalogueModel (issue 15, "Catalogue"): the catalogue page's table on a SQLite catalogue of
// four artifacts whose metadata and meshes the test chose (three synthetic stone tools with
// meshes, one without). It proves the rows and columns show those values; the field filters
// select exactly the artifacts that match (material=flint and site~abri: one) and a malformed
// filter is refused; an edit is saved at once, and an edit based on a row a colleague changed
// meanwhile (another connection) is reported through problem() and overwrites nothing;
// thumbnails arrive (thumbnailReady), are cached on disk and read back from there, and a new
// mesh version gets a new one; a rendered thumbnail of a tool is not blank.
#include <QDir>
#include <QFileInfo>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

#include <set>

#include "catalogue/catalogue.h"
#include "controllers/catalogue_model.h"
#include "controllers/mesh_arrays.h"
#include "controllers/thumbnail.h"
#include "synthetic/board_scene.h"

using namespace lithoscan;
using namespace lithoscan::ui;

namespace {

const synth::BoardScene& scene() {
    static const synth::BoardScene s = [] {
        synth::BoardOptions bo;
        bo.artifacts = 3;
        bo.seed = 2;
        bo.maxLength = 50;
        bo.targetEdge = 1.5;
        return synth::makeBoardScene(bo);
    }();
    return s;
}

// Pixels that are drawn (not transparent) and their distinct colours.
std::pair<int, int> drawnPixels(const QImage& image) {
    const QImage img = image.convertToFormat(QImage::Format_ARGB32);
    int drawn = 0;
    std::set<QRgb> colours;
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) {
            const QRgb p = img.pixel(x, y);
            if (qAlpha(p) == 0) continue;
            ++drawn;
            colours.insert(p);
        }
    return {drawn, static_cast<int>(colours.size())};
}

}  // namespace

class TestCatalogueModel : public QObject {
    Q_OBJECT

    QTemporaryDir dir_;
    QString location_;
    std::map<std::string, std::int64_t> ids_;
    std::map<std::string, std::size_t> faces_;

    int rowOf(const CatalogueModel& m, const std::string& inventory) const { return m.rowOf(ids_.at(inventory)); }

private slots:
    void initTestCase() {
        QVERIFY(dir_.isValid());
        location_ = dir_.filePath(QStringLiteral("test.lithocat"));
        cat::Catalogue c = cat::Catalogue::create(location_.toStdString());
        struct Item {
            const char *inventory, *site, *material;
        };
        const Item items[] = {{"A-1", "Abri du Poisson", "flint"},
                              {"A-2", "Abri Pataud", "quartzite"},
                              {"A-3", "Combe Grenal", "flint"},
                              {"A-4", "La Ferrassie", "flint"}};
        for (std::size_t k = 0; k < 4; ++k) {
            cat::ArtifactMetadata meta;
            meta.inventory = items[k].inventory;
            meta.collection = "LS";
            meta.site = items[k].site;
            meta.material = items[k].material;
            meta.context = "layer " + std::to_string(k + 1);
            const std::int64_t id = c.addArtifact(meta);
            ids_[meta.inventory] = id;
            if (k < 3) {
                const IndexedMesh tool = synth::posedArtifact(scene(), k).mesh;
                faces_[meta.inventory] = tool.triangles.size();
                c.storeMesh(id, toTriMesh(tool), "test");
            }
        }
    }

    void rowsAndColumnsShowTheCatalogue() {
        CatalogueModel m;
        QSignalSpy opened(&m, &CatalogueModel::opened);
        QVERIFY2(m.open(location_), qPrintable(m.error()));
        QCOMPARE(opened.count(), 1);
        QVERIFY(m.isOpen());
        QCOMPARE(m.rowCount(), 4);
        QCOMPARE(m.columnCount(), int{CatalogueModel::ColumnCount});
        QCOMPARE(m.headerData(CatalogueModel::Material, Qt::Horizontal).toString(), QStringLiteral("Material"));
        const int r = rowOf(m, "A-2");
        QVERIFY(r >= 0);
        QCOMPARE(m.data(m.index(r, CatalogueModel::Inventory)).toString(), QStringLiteral("A-2"));
        QCOMPARE(m.data(m.index(r, CatalogueModel::Site)).toString(), QStringLiteral("Abri Pataud"));
        QCOMPARE(m.data(m.index(r, CatalogueModel::Material)).toString(), QStringLiteral("quartzite"));
        QCOMPARE(m.data(m.index(r, CatalogueModel::Context)).toString(), QStringLiteral("layer 2"));
        QCOMPARE(m.data(m.index(r, CatalogueModel::Collection)).toString(), QStringLiteral("LS"));
        QCOMPARE(m.data(m.index(r, CatalogueModel::Faces)).toULongLong(), static_cast<qulonglong>(faces_.at("A-2")));
        QCOMPARE(m.data(m.index(r, CatalogueModel::Inventory), CatalogueModel::ArtifactIdRole).toLongLong(), ids_.at("A-2"));
        QVERIFY(!m.data(m.index(rowOf(m, "A-4"), CatalogueModel::Faces)).isValid());  // no mesh yet
        QVERIFY(m.flags(m.index(r, CatalogueModel::Site)) & Qt::ItemIsEditable);
        QVERIFY(!(m.flags(m.index(r, CatalogueModel::Faces)) & Qt::ItemIsEditable));
        QVERIFY(!(m.flags(m.index(r, CatalogueModel::Thumbnail)) & Qt::ItemIsEditable));

        // A missing catalogue is refused and the open one stays.
        QVERIFY(!m.open(dir_.filePath(QStringLiteral("missing.lithocat"))));
        QVERIFY(!m.error().isEmpty());
        QCOMPARE(m.location(), location_);
        QCOMPARE(m.rowCount(), 4);
        // A new one is made empty.
        CatalogueModel fresh;
        QVERIFY(fresh.open(dir_.filePath(QStringLiteral("new.lithocat")), true));
        QCOMPARE(fresh.rowCount(), 0);
    }

    void filtersSelectTheMatchingArtifacts() {
        CatalogueModel m;
        QVERIFY(m.open(location_));
        QVERIFY(m.setFilters({QStringLiteral("material=flint")}));
        QCOMPARE(m.rowCount(), 3);
        QVERIFY(m.setFilters({QStringLiteral("material=flint"), QStringLiteral("site~abri")}));
        QCOMPARE(m.rowCount(), 1);
        QCOMPARE(m.artifact(0).meta.inventory, std::string("A-1"));
        QVERIFY(m.setFilters({QStringLiteral("site~abri")}));
        QCOMPARE(m.rowCount(), 2);

        // Malformed: refused with a reason, the filters in force stay.
        for (const QString& bad : {QStringLiteral("material"), QStringLiteral("=flint"), QStringLiteral("~abri")}) {
            QVERIFY2(!m.setFilters({bad}), qPrintable(bad));
            QVERIFY(m.error().contains(QLatin1String("field=value")));
            QCOMPARE(m.rowCount(), 2);
        }
        QVERIFY(m.setFilters({}));
        QCOMPARE(m.rowCount(), 4);
    }

    void editsAreSavedAndAStaleOneOverwritesNothing() {
        CatalogueModel m;
        QVERIFY(m.open(location_));
        QSignalSpy problems(&m, &CatalogueModel::problem);

        // An edit through the table is saved at once: another connection sees it.
        const int r3 = rowOf(m, "A-3");
        QVERIFY(m.setData(m.index(r3, CatalogueModel::Material), QStringLiteral("chert")));
        QCOMPARE(m.data(m.index(r3, CatalogueModel::Material)).toString(), QStringLiteral("chert"));
        cat::Catalogue colleague = cat::Catalogue::open(location_.toStdString());
        QCOMPARE(colleague.artifactById(ids_.at("A-3")).meta.material, std::string("chert"));
        QCOMPARE(problems.count(), 0);

        // A colleague changes A-2 after this table listed it; this table's edit is stale.
        const int r2 = rowOf(m, "A-2");
        colleague.editArtifact(ids_.at("A-2"), {{"site", "Abri Pataud (east)"}}, 0);
        QVERIFY(!m.editField(r2, "site", "Abri Pataud (west)"));
        QCOMPARE(problems.count(), 1);
        QVERIFY(!problems.at(0).at(0).toString().isEmpty());
        QCOMPARE(problems.at(0).at(0).toString(), m.error());
        QCOMPARE(colleague.artifactById(ids_.at("A-2")).meta.site, std::string("Abri Pataud (east)"));  // not overwritten
        // The table now shows the colleague's value, and an edit made on it goes through.
        QCOMPARE(m.data(m.index(r2, CatalogueModel::Site)).toString(), QStringLiteral("Abri Pataud (east)"));
        QVERIFY2(m.editField(r2, "site", "Abri Pataud (west)"), qPrintable(m.error()));
        QCOMPARE(colleague.artifactById(ids_.at("A-2")).meta.site, std::string("Abri Pataud (west)"));

        // A free field of the lab's own.
        QVERIFY(m.editField(r2, "drawer", "12"));
        QCOMPARE(colleague.artifactById(ids_.at("A-2")).meta.fields.at("drawer"), std::string("12"));
        // Columns without a field are not edited.
        QVERIFY(!m.setData(m.index(r2, CatalogueModel::Faces), 3));
    }

    void thumbnailsArriveAndAreCachedOnDisk() {
        const QString cache = dir_.filePath(QStringLiteral("thumbs"));
        CatalogueModel m;
        QVERIFY(m.open(location_));
        m.setThumbnailCache(cache);
        QSignalSpy ready(&m, &CatalogueModel::thumbnailReady);
        for (int r = 0; r < m.rowCount(); ++r) QVERIFY(!m.data(m.index(r, CatalogueModel::Thumbnail), Qt::DecorationRole).isValid());
        QTRY_COMPARE_WITH_TIMEOUT(ready.count(), 3, 120000);  // the three with meshes
        std::set<qint64> got;
        for (const auto& call : ready) got.insert(call.at(0).toLongLong());
        QCOMPARE(got, (std::set<qint64>{ids_.at("A-1"), ids_.at("A-2"), ids_.at("A-3")}));
        for (const char* inv : {"A-1", "A-2", "A-3"}) {
            const qint64 id = ids_.at(inv);
            const QImage t = m.thumbnail(id);
            QVERIFY(!t.isNull());
            const auto [drawn, colours] = drawnPixels(t);
            QVERIFY2(drawn > t.width() * t.height() / 10, inv);
            QVERIFY2(colours > 4, inv);
            const int row = m.rowOf(id);
            QCOMPARE(m.data(m.index(row, CatalogueModel::Thumbnail), Qt::DecorationRole).value<QImage>(), t);
            const QString file = thumbnailPath(cache, location_, id, m.artifact(row).currentMesh->version);
            QVERIFY2(QFileInfo::exists(file), qPrintable(file));
        }
        QVERIFY(m.thumbnail(ids_.at("A-4")).isNull());  // no mesh, no thumbnail

        // A new mesh version of A-3 (processed again): after refresh() its thumbnail is made again.
        const qint64 id3 = ids_.at("A-3");
        const QImage old3 = m.thumbnail(id3);
        {
            cat::Catalogue colleague = cat::Catalogue::open(location_.toStdString());
            colleague.storeMesh(id3, toTriMesh(synth::posedArtifact(scene(), 0).mesh), "test again");
        }
        m.refresh();
        const int row3 = m.rowOf(id3);
        QCOMPARE(m.artifact(row3).currentMesh->version, 2);
        QVERIFY(!m.data(m.index(row3, CatalogueModel::Thumbnail), Qt::DecorationRole).isValid());  // the old one is gone
        QTRY_COMPARE_WITH_TIMEOUT(ready.count(), 4, 120000);
        QCOMPARE(ready.at(3).at(0).toLongLong(), id3);
        QVERIFY(m.thumbnail(id3) != old3);
        QVERIFY(QFileInfo::exists(thumbnailPath(cache, location_, id3, 2)));
        QCOMPARE(m.thumbnail(ids_.at("A-2")).isNull(), false);  // the others stay

        // A second table on the same cache reads the file instead of rendering: a file replaced
        // by a plain square comes back as that square.
        const qint64 id1 = ids_.at("A-1");
        const QString file1 = thumbnailPath(cache, location_, id1, m.artifact(m.rowOf(id1)).currentMesh->version);
        QImage marker(64, 64, QImage::Format_ARGB32);
        marker.fill(QColor(255, 0, 255));
        QVERIFY(marker.save(file1));
        CatalogueModel again;
        QVERIFY(again.open(location_));
        again.setThumbnailCache(cache);
        QSignalSpy readyAgain(&again, &CatalogueModel::thumbnailReady);
        again.data(again.index(again.rowOf(id1), CatalogueModel::Thumbnail), Qt::DecorationRole);
        QTRY_COMPARE_WITH_TIMEOUT(readyAgain.count(), 1, 60000);
        QCOMPARE(again.thumbnail(id1).convertToFormat(QImage::Format_ARGB32).pixel(10, 10), QColor(255, 0, 255).rgba());
        // Another catalogue's thumbnails have files of their own.
        QVERIFY(thumbnailPath(cache, QStringLiteral("/elsewhere.lithocat"), id1, 1) != thumbnailPath(cache, location_, id1, 1));
        QVERIFY(thumbnailPath(cache, location_, id1, 2) != thumbnailPath(cache, location_, id1, 1));
    }

    void aRenderedThumbnailIsNotBlank() {
        const MeshArrays tool = toArrays(synth::posedArtifact(scene(), 0).mesh);
        const QImage plain = renderThumbnail(tool, {}, QSize(96, 96));
        QCOMPARE(plain.size(), QSize(96, 96));
        const auto [drawn, colours] = drawnPixels(plain);
        QVERIFY(drawn > 96 * 96 / 10);
        QVERIFY(colours > 8);  // shaded, not a flat silhouette

        // Labelled faces take their label's colour: every face scar 1.
        MeshArrays scar = tool;
        scar.labels.assign(scar.faceCount(), 1);
        const cat::Legend legend = cat::defaultLegend(scar.labels);
        const QImage red = renderThumbnail(scar, legend, QSize(96, 96));
        const std::uint32_t c = cat::labelColour(legend, 1);
        const int cr = static_cast<int>((c >> 16) & 0xff), cg = static_cast<int>((c >> 8) & 0xff), cb = static_cast<int>(c & 0xff);
        int matching = 0, drawnScar = 0;
        const QImage img = red.convertToFormat(QImage::Format_ARGB32);
        for (int y = 0; y < img.height(); ++y)
            for (int x = 0; x < img.width(); ++x) {
                const QRgb p = img.pixel(x, y);
                if (qAlpha(p) == 0) continue;
                ++drawnScar;
                // A shade of the label's colour: the channels keep their order.
                matching += (cr >= cg) == (qRed(p) >= qGreen(p)) && (cg >= cb) == (qGreen(p) >= qBlue(p));
            }
        QVERIFY(drawnScar > 0);
        QVERIFY(matching > drawnScar * 9 / 10);
        QVERIFY(red != plain);

        // Nothing to draw: a transparent image.
        QCOMPARE(drawnPixels(renderThumbnail(MeshArrays{}, {}, QSize(32, 32))).first, 0);
    }
};

QTEST_MAIN(TestCatalogueModel)
#include "test_catalogue_model.moc"
