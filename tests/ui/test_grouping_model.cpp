// GroupingModel (issue 15, "Grouping"): the grouping page's table and the curator's edits on a
// sampled synthetic board whose tools are known (tests/unit/processing/board_fixture.h): four
// tools well apart are four rows of one tool each; merge, split with a lasso and exclude change
// the rows they name and leave the other rows' typed inventory numbers where they were;
// numbering follows the board order; only the inventory column is editable; edits core
// refuses leave the table as it was and say why in error(); groupAt() finds a tool by a point
// of its footprint.
// oneTBB (board_fixture.h, through session_board_fixture.h) names a member emit(): it comes
// before Qt, whose emit is a macro.
#include "session_board_fixture.h"

#include <QSignalSpy>
#include <QTest>

#include <map>
#include <set>

#include "controllers/grouping_model.h"

using namespace lithoscan;
using namespace lithoscan::ui;

namespace {

const test::SampledBoard& board() {
    static const test::SampledBoard b = test::sampledToolBoard(4, 8);
    return b;
}

std::shared_ptr<const pipeline::SessionBoard> sessionBoard() { return test::sessionBoardOf(board()); }

// The scene's tools in a group, by points.
std::map<int, std::size_t> toolsOf(const proc::Group& g) {
    std::map<int, std::size_t> n;
    for (auto i : g.points) ++n[board().artifact[i]];
    return n;
}

QStringList inventories(const GroupingModel& m) {
    QStringList out;
    for (int r = 0; r < m.rowCount(); ++r) out << m.data(m.index(r, GroupingModel::Inventory)).toString();
    return out;
}

// A model with the board's grouping and inventory numbers A, B, C, D typed in.
void setUp(GroupingModel& m) {
    m.setBoard(sessionBoard(), proc::groupArtifacts(board().points));
    const QStringList typed{QStringLiteral("A"), QStringLiteral("B"), QStringLiteral("C"), QStringLiteral("D")};
    for (int r = 0; r < m.rowCount(); ++r) QVERIFY(m.setData(m.index(r, GroupingModel::Inventory), typed[r]));
}

}  // namespace

class TestGroupingModel : public QObject {
    Q_OBJECT

private slots:
    void aRowPerToolWithItsPoints() {
        GroupingModel m;
        QSignalSpy changed(&m, &GroupingModel::groupsChanged);
        m.setBoard(sessionBoard(), proc::groupArtifacts(board().points));
        QCOMPARE(changed.count(), 1);
        QCOMPARE(m.rowCount(), 4);
        QCOMPARE(m.columnCount(), int{GroupingModel::ColumnCount});
        std::set<int> tools;
        for (int r = 0; r < m.rowCount(); ++r) {
            const proc::Group& g = m.groups().groups[static_cast<std::size_t>(r)];
            QCOMPARE(m.data(m.index(r, GroupingModel::Number)).toInt(), r + 1);
            QCOMPARE(m.data(m.index(r, GroupingModel::Points)).toULongLong(), static_cast<qulonglong>(g.points.size()));
            QVERIFY(m.data(m.index(r, GroupingModel::Size)).toString().contains(QLatin1String(" mm")));
            QVERIFY(m.data(m.index(r, GroupingModel::Inventory)).toString().isEmpty());
            const auto t = toolsOf(g);
            QCOMPARE(t.size(), std::size_t{1});  // one tool a row
            tools.insert(t.begin()->first);
        }
        QCOMPARE(tools.size(), std::size_t{4});
    }

    void onlyTheInventoryColumnIsEditable() {
        GroupingModel m;
        m.setBoard(sessionBoard(), proc::groupArtifacts(board().points));
        QVERIFY(m.flags(m.index(0, GroupingModel::Inventory)) & Qt::ItemIsEditable);
        for (int c : {GroupingModel::Number, GroupingModel::Points, GroupingModel::Size, GroupingModel::Flags}) {
            QVERIFY(!(m.flags(m.index(0, c)) & Qt::ItemIsEditable));
            QVERIFY(!m.setData(m.index(0, c), QStringLiteral("x")));
        }
        QSignalSpy data(&m, &QAbstractItemModel::dataChanged);
        QVERIFY(m.setData(m.index(2, GroupingModel::Inventory), QStringLiteral("  LS-17 ")));
        QCOMPARE(data.count(), 1);
        QCOMPARE(m.inventory(2), QStringLiteral("LS-17"));  // trimmed
        QCOMPARE(m.data(m.index(2, GroupingModel::Inventory)).toString(), QStringLiteral("LS-17"));
        const std::map<int, std::string> typed{{2, "LS-17"}};
        QCOMPARE(m.inventories(), typed);  // only typed numbers go to the processing job
    }

    void numberingFollowsTheBoardOrder() {
        GroupingModel m;
        setUp(m);
        QVERIFY(m.number(QStringLiteral("2026-LS-{n:04}"), 7));
        QCOMPARE(inventories(m), (QStringList{QStringLiteral("2026-LS-0007"), QStringLiteral("2026-LS-0008"),
                                              QStringLiteral("2026-LS-0009"), QStringLiteral("2026-LS-0010")}));
        // The board order: centroids by x.
        for (int r = 1; r < m.rowCount(); ++r)
            QVERIFY(m.groups().groups[static_cast<std::size_t>(r - 1)].centroid.x() <= m.groups().groups[static_cast<std::size_t>(r)].centroid.x());
        // A pattern without {n} is refused and changes nothing.
        QVERIFY(!m.number(QStringLiteral("2026-LS")));
        QVERIFY(!m.error().isEmpty());
        QCOMPARE(m.inventory(0), QStringLiteral("2026-LS-0007"));
    }

    void mergeKeepsTheUntouchedRows() {
        GroupingModel m;
        setUp(m);
        const auto before = m.groups();
        m.confirm();
        QSignalSpy confirmed(&m, &GroupingModel::confirmedChanged);
        QVERIFY(m.merge({2, 1}));
        QCOMPARE(m.rowCount(), 3);
        QCOMPARE(inventories(m), (QStringList{QStringLiteral("A"), QStringLiteral("B"), QStringLiteral("D")}));
        QCOMPARE(m.groups().groups[1].points.size(), before.groups[1].points.size() + before.groups[2].points.size());
        QCOMPARE(toolsOf(m.groups().groups[1]).size(), std::size_t{2});
        QCOMPARE(m.groups().groups[0].points, before.groups[0].points);
        QCOMPARE(m.groups().groups[2].points, before.groups[3].points);
        // An edit asks for the curator's confirmation again.
        QVERIFY(!m.confirmed());
        QCOMPARE(confirmed.count(), 1);
    }

    void aLassoSplitsAGroupAfterItself() {
        GroupingModel m;
        setUp(m);
        const auto before = m.groups();
        const proc::Group& g = before.groups[1];
        // The left half of the tool's box.
        const double x0 = g.bounds.min.x() - 1, x1 = g.centroid.x(), y0 = g.bounds.min.y() - 1, y1 = g.bounds.max.y() + 1;
        const std::vector<Eigen::Vector2d> lasso{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
        QVERIFY(m.split(1, lasso));
        QCOMPARE(m.rowCount(), 5);
        QCOMPARE(inventories(m), (QStringList{QStringLiteral("A"), QStringLiteral("B"), QString(), QStringLiteral("C"), QStringLiteral("D")}));
        const auto& out = m.groups().groups[1];
        const auto& in = m.groups().groups[2];
        QCOMPARE(out.points.size() + in.points.size(), g.points.size());
        for (auto i : in.points) QVERIFY(board().points.position(i).x() <= x1);
        for (auto i : out.points) QVERIFY(board().points.position(i).x() > x1);
        QCOMPARE(m.groups().groups[3].points, before.groups[2].points);
    }

    void excludeDropsTheRowsNamed() {
        GroupingModel m;
        setUp(m);
        const auto before = m.groups();
        QVERIFY(m.exclude({0, 2}));
        QCOMPARE(m.rowCount(), 2);
        QCOMPARE(inventories(m), (QStringList{QStringLiteral("B"), QStringLiteral("D")}));
        QCOMPARE(m.groups().groups[0].points, before.groups[1].points);
        QCOMPARE(m.groups().groups[1].points, before.groups[3].points);
        QCOMPARE(m.data(m.index(1, GroupingModel::Number)).toInt(), 2);  // renumbered
    }

    void badEditsAreRefusedAndChangeNothing() {
        GroupingModel m;
        setUp(m);
        const auto before = m.groups();
        QSignalSpy changed(&m, &GroupingModel::groupsChanged);
        QVERIFY(!m.merge({1}));
        QVERIFY(m.error().contains(QLatin1String("two")));
        QVERIFY(!m.merge({0, 9}));
        QVERIFY(m.error().contains(QLatin1String("9")));
        // A lasso far from the group holds none of its points; one around it all holds all.
        QVERIFY(!m.split(0, {{-50, -50}, {-40, -50}, {-40, -40}}));
        QVERIFY(m.error().contains(QLatin1String("none")));
        const proc::Group& g = before.groups[0];
        const double x0 = g.bounds.min.x() - 5, x1 = g.bounds.max.x() + 5, y0 = g.bounds.min.y() - 5, y1 = g.bounds.max.y() + 5;
        QVERIFY(!m.split(0, {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}));
        QVERIFY(m.error().contains(QLatin1String("all")));
        QVERIFY(!m.exclude({4}));
        QCOMPARE(changed.count(), 0);
        QCOMPARE(m.rowCount(), 4);
        QCOMPARE(inventories(m), (QStringList{QStringLiteral("A"), QStringLiteral("B"), QStringLiteral("C"), QStringLiteral("D")}));
        for (std::size_t k = 0; k < 4; ++k) QCOMPARE(m.groups().groups[k].points, before.groups[k].points);

        // Before any board was read there is nothing to edit.
        GroupingModel empty;
        QVERIFY(!empty.merge({0, 1}));
        QVERIFY(!empty.error().isEmpty());
        QVERIFY(!empty.split(0, {{0, 0}, {1, 0}, {1, 1}}));
        QVERIFY(!empty.error().isEmpty());
    }

    void groupAtFindsAToolByItsFootprint() {
        GroupingModel m;
        setUp(m);
        for (int r = 0; r < m.rowCount(); ++r) {
            const proc::Group& g = m.groups().groups[static_cast<std::size_t>(r)];
            // The tool's scene footprint centre lies on it.
            const int tool = toolsOf(g).begin()->first;
            Eigen::Vector2d c = Eigen::Vector2d::Zero();
            const auto& fp = board().scene.artifacts[static_cast<std::size_t>(tool)].footprint;
            for (const auto& p : fp) c += p;
            c /= static_cast<double>(fp.size());
            QCOMPARE(m.groupAt(c.x(), c.y()), r);
        }
        QCOMPARE(m.groupAt(-100, -100), -1);
        QCOMPARE(m.groupAt(5, 5), -1);  // the board's corner, inside its 10 mm border
    }
};

QTEST_GUILESS_MAIN(TestGroupingModel)
#include "test_grouping_model.moc"
