// ProcessingQueue (issue 15, "Processing"): the confirmed groups of a sampled synthetic board
// (tests/unit/processing/board_fixture.h: three tools well apart) through core's session job
// in worker threads, as the processing page shows them. A row per artifact goes Waiting ->
// (Running ->) Done and never back; each finished artifact is in the catalogue under the number
// the curator typed; Cancel on one row gives that row Cancelled (and nothing stored) while the
// others finish; a group that cannot make a surface (three points) shows Failed with core's
// message while the others finish; a job that cannot start (its catalogue cannot be made) fails
// every row with the reason; Cancel all leaves no row Waiting or Running and the job ends.
// oneTBB (board_fixture.h, through session_board_fixture.h) names a member emit(): it comes
// before Qt, whose emit is a macro.
#include "session_board_fixture.h"

#include <QFile>
#include <QFileInfo>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

#include <map>

#include "catalogue/catalogue.h"
#include "controllers/processing_queue.h"

using namespace lithoscan;
using namespace lithoscan::ui;

using RowState = ProcessingQueue::RowState;

namespace {

const test::SampledBoard& board() {
    static const test::SampledBoard b = test::sampledToolBoard(3, 5, 50);
    return b;
}

std::shared_ptr<const pipeline::SessionBoard> sessionBoard() { return test::sessionBoardOf(board()); }

// The board's grouping, with a fourth group of three points of the first tool: too few for a
// surface.
proc::GroupingResult groupsWithATinyOne() {
    proc::GroupingResult g = proc::groupArtifacts(board().points);
    proc::Group tiny;
    tiny.id = static_cast<int>(g.groups.size());
    tiny.points.assign(g.groups[0].points.begin(), g.groups[0].points.begin() + 3);
    for (auto i : tiny.points) tiny.bounds.extend(board().points.position(i));
    g.groups.push_back(tiny);
    return g;
}

const char* stateName(RowState s) {
    switch (s) {
        case RowState::Waiting: return "Waiting";
        case RowState::Running: return "Running";
        case RowState::Done: return "Done";
        case RowState::Failed: return "Failed";
        case RowState::Cancelled: return "Cancelled";
    }
    return "?";
}

}  // namespace

class TestProcessingQueue : public QObject {
    Q_OBJECT

    QTemporaryDir dir_;

    pipeline::SessionProcessing job(const QString& name) const {
        pipeline::SessionProcessing j;
        j.session = dir_.filePath(name + QStringLiteral("-session")).toStdString();
        j.out = dir_.filePath(name + QStringLiteral("-out")).toStdString();
        j.catalogue = dir_.filePath(name + QStringLiteral(".lithocat")).toStdString();
        j.inventories = {{0, "PQ-1"}, {1, "PQ-2"}, {2, "PQ-3"}};  // the tiny group's is the pattern's
        return j;
    }

private slots:
    void initTestCase() {
        QVERIFY(dir_.isValid());
        QCOMPARE(proc::groupArtifacts(board().points).groups.size(), std::size_t{3});
    }

    void oneCancelledOneFailedTheOthersDone() {
        const pipeline::SessionProcessing j = job(QStringLiteral("mixed"));
        ProcessingQueue q;
        // Every state each row is seen in, in order.
        std::map<int, std::vector<RowState>> seen;
        auto record = [&] {
            for (int r = 0; r < q.rowCount(); ++r) {
                auto& s = seen[r];
                if (s.empty() || s.back() != q.rowState(r)) s.push_back(q.rowState(r));
            }
        };
        connect(&q, &QAbstractItemModel::dataChanged, this, record);
        connect(&q, &QAbstractItemModel::modelReset, this, record);
        QSignalSpy finishedSpy(&q, &ProcessingQueue::finished);
        QSignalSpy artifactSpy(&q, &ProcessingQueue::artifactFinished);

        q.start(j, sessionBoard(), groupsWithATinyOne());
        QVERIFY(q.running());
        QCOMPARE(q.rowCount(), 4);
        QCOMPARE(q.rowName(0), QStringLiteral("PQ-1"));
        QCOMPARE(q.rowName(3), QStringLiteral("group 4"));
        for (int r = 0; r < 4; ++r) QCOMPARE(q.rowState(r), RowState::Waiting);
        q.cancel(1);  // before it starts: its own stop token, not the job's

        QVERIFY(finishedSpy.wait(900000));
        QCOMPARE(finishedSpy.count(), 1);
        QCOMPARE(finishedSpy.at(0).at(0).toInt(), 2);  // done
        QCOMPARE(finishedSpy.at(0).at(1).toInt(), 1);  // failed
        QCOMPARE(finishedSpy.at(0).at(2).toInt(), 1);  // cancelled
        QVERIFY(!q.running());
        QCOMPARE(artifactSpy.count(), 4);  // the cancelled and the failed one are announced too

        for (int r : {0, 2}) {
            QVERIFY2(q.rowState(r) == RowState::Done, qPrintable(q.rowMessage(r)));
            QVERIFY(q.rowMessage(r).contains(QLatin1String("triangles")));
            QCOMPARE(q.data(q.index(r, ProcessingQueue::Progress), ProcessingQueue::ProgressRole).toInt(), 100);
        }
        QCOMPARE(q.rowState(1), RowState::Cancelled);
        QCOMPARE(q.rowState(3), RowState::Failed);
        QVERIFY(!q.rowMessage(3).isEmpty());
        QCOMPARE(q.data(q.index(3, ProcessingQueue::Result)).toString(), q.rowMessage(3));
        QVERIFY(q.data(q.index(3, ProcessingQueue::Artifact), Qt::ForegroundRole).isValid());  // shown in red

        // The rows' states went forward only: Waiting, (Running,) then their end.
        for (const auto& [r, states] : seen) {
            QString path;
            for (RowState s : states) path += QLatin1String(stateName(s)) + QLatin1Char(' ');
            QVERIFY2(states.front() == RowState::Waiting, qPrintable(path));
            QVERIFY2(states.back() == q.rowState(r), qPrintable(path));
            QVERIFY2(states.size() <= 3, qPrintable(path));
            if (states.size() == 3) QVERIFY2(states[1] == RowState::Running, qPrintable(path));
        }
        // (Whether a row is caught Running depends on the 10 Hz refresh and the machine's speed: a
        // small tool may go from Waiting to Done between two refreshes, so it is not required.)

        // The finished artifacts are in the catalogue under the typed numbers, the others not.
        cat::Catalogue c = cat::Catalogue::open(j.catalogue);
        QCOMPARE(c.list().size(), std::size_t{2});
        QVERIFY(c.findArtifact("PQ-1").has_value());
        QVERIFY(c.findArtifact("PQ-3").has_value());
        QVERIFY(!c.findArtifact("PQ-2").has_value());
        QCOMPARE(q.outputFolder(), QString::fromStdString(j.out.string()));
    }

    void aJobThatCannotStartFailsEveryRowWithItsReason() {
        // The catalogue would lie under a plain file: the job fails before any artifact.
        QFile plain(dir_.filePath(QStringLiteral("plain-file")));
        QVERIFY(plain.open(QIODevice::WriteOnly));
        plain.close();
        pipeline::SessionProcessing j = job(QStringLiteral("broken"));
        j.catalogue = dir_.filePath(QStringLiteral("plain-file/broken.lithocat")).toStdString();
        ProcessingQueue q;
        QSignalSpy finishedSpy(&q, &ProcessingQueue::finished);
        q.start(j, sessionBoard(), proc::groupArtifacts(board().points));
        QVERIFY(finishedSpy.wait(900000));
        QCOMPARE(finishedSpy.at(0).at(0).toInt(), 0);
        QCOMPARE(finishedSpy.at(0).at(1).toInt(), 3);  // failed, not "cancelled": nobody cancelled
        QCOMPARE(finishedSpy.at(0).at(2).toInt(), 0);
        for (int r = 0; r < q.rowCount(); ++r) {
            QCOMPARE(q.rowState(r), RowState::Failed);
            QVERIFY2(q.rowMessage(r).contains(QLatin1String("plain-file")), qPrintable(q.rowMessage(r)));
        }
    }

    void cancelAllEndsTheJob() {
        const pipeline::SessionProcessing j = job(QStringLiteral("all"));
        ProcessingQueue q;
        QSignalSpy finishedSpy(&q, &ProcessingQueue::finished);
        q.start(j, sessionBoard(), proc::groupArtifacts(board().points));
        q.cancelAll();
        QVERIFY(finishedSpy.wait(900000));
        const int done = finishedSpy.at(0).at(0).toInt(), failed = finishedSpy.at(0).at(1).toInt(), cancelled = finishedSpy.at(0).at(2).toInt();
        QCOMPARE(done + failed + cancelled, 3);
        QCOMPARE(failed, 0);
        QVERIFY(cancelled >= 1);
        int stored = 0;
        for (int r = 0; r < q.rowCount(); ++r) {
            QVERIFY(q.rowState(r) == RowState::Cancelled || q.rowState(r) == RowState::Done);
            stored += q.rowState(r) == RowState::Done;
        }
        QCOMPARE(stored, done);
        if (QFileInfo::exists(QString::fromStdString(j.catalogue)))
            QCOMPARE(cat::Catalogue::open(j.catalogue).list().size(), static_cast<std::size_t>(done));

        // The queue takes a new job once the old one has ended.
        QSignalSpy again(&q, &ProcessingQueue::finished);
        pipeline::SessionProcessing j2 = job(QStringLiteral("again"));
        proc::GroupingResult one = proc::groupArtifacts(board().points);
        one.groups.resize(1);
        q.start(j2, sessionBoard(), one);
        QVERIFY(again.wait(900000));
        QCOMPARE(q.rowCount(), 1);
        QVERIFY2(q.rowState(0) == RowState::Done, qPrintable(q.rowMessage(0)));
    }
};

QTEST_GUILESS_MAIN(TestProcessingQueue)
#include "test_processing_queue.moc"
