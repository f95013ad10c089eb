// The catalogue's safety guarantees (issue 14, "Safety") with real processes, on SQLite and on
// PostgreSQL: a save killed (SIGKILL) at random moments leaves the catalogue as before the save
// or with all of it, and `check` agrees; on SQLite a second writer waits for the first or, when
// it cannot wait long enough, is told that another program is writing; on both engines an edit
// based on a stale row version is refused, names who changed the artifact and never overwrites
// that change; on PostgreSQL a session the server ends is reported as a lost connection and
// loses nothing already saved. The child processes are catalogue_worker.cpp.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <QSqlDatabase>
#include <QSqlQuery>
#include <QVariant>

#include <gtest/gtest.h>

#include "catalogue/catalogue.h"
#include "catalogue_worker_data.h"
#include "support/test_databases.h"
#include "test_support.h"

using namespace lithoscan;
using namespace lithoscan::cat;
namespace data = lithoscan::test::worker;
using Clock = std::chrono::steady_clock;

namespace {

constexpr const char* kInventory = "2026-LS-0001";
constexpr int kExitConflict = 3, kExitBusy = 4;  // catalogue_worker's exit codes

double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The complete lines of `text` (a line the child had not finished is left out).
std::vector<std::string> linesOf(const std::string& text) {
    std::vector<std::string> lines;
    std::size_t start = 0;
    for (std::size_t end = text.find('\n'); end != std::string::npos; end = text.find('\n', start)) {
        lines.push_back(text.substr(start, end - start));
        start = end + 1;
    }
    return lines;
}

bool hasLine(const std::string& text, const std::string& prefix) {
    for (const std::string& line : linesOf(text))
        if (line.rfind(prefix, 0) == 0) return true;
    return false;
}

// The number after the last line "PREFIX<number>".
std::optional<long long> lastNumber(const std::string& text, const std::string& prefix) {
    std::optional<long long> n;
    for (const std::string& line : linesOf(text))
        if (line.rfind(prefix, 0) == 0) n = std::stoll(line.substr(prefix.size()));
    return n;
}

std::string joined(const std::vector<std::string>& lines) {
    std::string s;
    for (const std::string& l : lines) s += "  " + l + "\n";
    return s;
}

// catalogue_worker as a child process, its stdout and stderr in one pipe that we read. (core's
// ChildProcess writes to a log file and stops with SIGTERM first; these tests need SIGKILL at a
// chosen moment and the output read as it comes.) Killed and reaped when the object goes away.
class Worker {
public:
    explicit Worker(const std::vector<std::string>& args) {
        std::vector<std::string> argv{CATALOGUE_WORKER};
        argv.insert(argv.end(), args.begin(), args.end());
        std::vector<char*> cargv;
        for (std::string& a : argv) cargv.push_back(a.data());
        cargv.push_back(nullptr);
        int fds[2];
        if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe2 failed");
        pid_ = ::fork();
        if (pid_ < 0) throw std::runtime_error("fork failed");
        if (pid_ == 0) {
            // Only async-signal-safe calls between fork and exec.
            ::dup2(fds[1], STDOUT_FILENO);
            ::dup2(fds[1], STDERR_FILENO);
            ::execv(cargv[0], cargv.data());
            ::_exit(127);
        }
        ::close(fds[1]);
        fd_ = fds[0];
    }
    ~Worker() {
        if (pid_ > 0) {
            ::kill(pid_, SIGKILL);
            ::waitpid(pid_, nullptr, 0);
        }
        if (fd_ >= 0) ::close(fd_);
    }
    Worker(const Worker&) = delete;
    Worker& operator=(const Worker&) = delete;

    // Everything it has written so far.
    const std::string& output() {
        while (pump(0) > 0) {
        }
        return out_;
    }

    // Waits up to `seconds` for a line starting with `prefix`; false when none came (or it ended).
    bool waitForLine(const std::string& prefix, double seconds) {
        const auto start = Clock::now();
        while (!hasLine(out_, prefix)) {
            const double left = seconds - secondsSince(start);
            if (left <= 0 || pump(static_cast<int>(left * 1000) + 1) < 0) return hasLine(out_, prefix);
        }
        return true;
    }

    // SIGKILL now. False when it had ended by itself already.
    bool kill() {
        int status = 0;
        const bool running = ::waitpid(pid_, &status, WNOHANG) == 0;
        if (running) {
            ::kill(pid_, SIGKILL);
            ::waitpid(pid_, &status, 0);
        }
        pid_ = -1;
        drain();
        return running;
    }

    // Waits up to `seconds` for it to end: its exit code (-1 when a signal ended it, or it did
    // not end in time, which fails the test).
    int wait(double seconds) {
        const auto start = Clock::now();
        while (fd_ >= 0) {
            const double left = seconds - secondsSince(start);
            if (left <= 0) {
                ADD_FAILURE() << "catalogue_worker did not end within " << seconds << " s; its output:\n" << out_;
                kill();
                return -1;
            }
            pump(static_cast<int>(left * 1000) + 1);
        }
        int status = 0;
        ::waitpid(pid_, &status, 0);
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }

private:
    // Reads what arrives within `ms`: the byte count, 0 for none, -1 once the pipe is closed.
    int pump(int ms) {
        if (fd_ < 0) return -1;
        pollfd p{fd_, POLLIN, 0};
        const int ready = ::poll(&p, 1, ms);
        if (ready <= 0) return 0;
        char buffer[4096];
        const ssize_t n = ::read(fd_, buffer, sizeof buffer);
        if (n > 0) {
            out_.append(buffer, static_cast<std::size_t>(n));
            return static_cast<int>(n);
        }
        if (n < 0 && errno == EINTR) return 0;
        ::close(fd_);
        fd_ = -1;
        return -1;
    }
    void drain() {
        while (pump(1000) >= 0) {
        }
    }

    pid_t pid_ = -1;
    int fd_ = -1;
    std::string out_;
};

enum class Engine { Sqlite, Postgres };

std::string engineName(const ::testing::TestParamInfo<Engine>& info) {
    return info.param == Engine::Sqlite ? "SQLite" : "PostgreSQL";
}

// One test's catalogue: a .lithocat in a scratch folder, or a fresh database on the test server,
// with one artifact whose notes are "save 0". The scratch folder also holds the go-files.
class Place {
public:
    explicit Place(Engine engine) {
        if (engine == Engine::Postgres) {
            pg_ = std::make_unique<lithoscan::test::FreshPostgresDatabase>();
            location_ = pg_->url();
        } else {
            location_ = (dir_ / "processes.lithocat").string();
        }
        Catalogue catalogue = Catalogue::create(location_, withUser("setup"));
        ArtifactMetadata meta;
        meta.inventory = kInventory;
        meta.notes = data::notesOf(0);
        catalogue.addArtifact(meta);
    }

    const std::string& location() const { return location_; }
    std::filesystem::path file(const std::string& name) const { return dir_ / name; }
    bool postgres() const { return pg_ != nullptr; }
    Catalogue open(const std::string& user = "tester") const { return Catalogue::open(location_, withUser(user)); }

    // PostgreSQL: the server process of a killed client can still be finishing (a COMMIT it had
    // received, or the rollback): wait until no session is left on the database, so that what
    // the test reads next cannot change under it. Needs every Catalogue of the test closed.
    void waitUntilNoSessions() const {
        if (!pg_) return;
        const auto start = Clock::now();
        for (;;) {
            long long sessions = -1;
            lithoscan::test::detail::withAdminConnection(pg_->server(), "sessions", [&](QSqlDatabase& db) {
                QSqlQuery q(db);
                q.prepare(QStringLiteral("SELECT COUNT(*) FROM pg_stat_activity WHERE datname = ?"));
                q.addBindValue(QString::fromStdString(pg_->name()));
                if (q.exec() && q.next()) sessions = q.value(0).toLongLong();
            });
            if (sessions == 0) return;
            if (secondsSince(start) > 10) {
                ADD_FAILURE() << sessions << " sessions still on " << pg_->name() << " 10 s after the client was killed";
                return;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
    }

    // PostgreSQL: ends every session on the database from another connection, as a server restart
    // or an administrator would, and waits until they are gone. The number of sessions ended.
    int terminateSessions() const {
        int ended = 0;
        lithoscan::test::detail::withAdminConnection(pg_->server(), "terminate", [&](QSqlDatabase& db) {
            QSqlQuery q(db);
            q.prepare(QStringLiteral("SELECT pg_terminate_backend(pid) FROM pg_stat_activity WHERE datname = ? AND pid <> pg_backend_pid()"));
            q.addBindValue(QString::fromStdString(pg_->name()));
            if (q.exec())
                while (q.next()) ended += q.value(0).toBool() ? 1 : 0;
        });
        waitUntilNoSessions();
        return ended;
    }

private:
    static OpenOptions withUser(const std::string& user) {
        OpenOptions o;
        o.user = user;
        return o;
    }

    lithoscan::test::ScratchDir dir_;
    std::unique_ptr<lithoscan::test::FreshPostgresDatabase> pg_;
    std::string location_;
};

std::vector<HistoryEntry> notesEdits(Catalogue& catalogue) {
    std::vector<HistoryEntry> edits;
    for (const HistoryEntry& h : catalogue.history(catalogue.artifact(kInventory).id))
        if (h.action == "edited" && h.field == "notes") edits.push_back(h);
    return edits;
}

unsigned testSeed() {
    if (const char* s = std::getenv("LITHOSCAN_TEST_SEED"); s && *s) return static_cast<unsigned>(std::strtoul(s, nullptr, 10));
    return std::random_device{}();
}

class CatalogueProcesses : public ::testing::TestWithParam<Engine> {
protected:
    void SetUp() override { place_ = std::make_unique<Place>(GetParam()); }
    std::unique_ptr<Place> place_;
};

class CatalogueProcessesPostgres : public ::testing::Test {
protected:
    void SetUp() override { place_ = std::make_unique<Place>(Engine::Postgres); }
    std::unique_ptr<Place> place_;
};

}  // namespace

// --- a save killed half-way -------------------------------------------------------------------

// Each round starts a worker that saves in a loop (mesh version + annotation version + notes,
// one transaction per save) and kills it after a random 50-1500 ms. The catalogue must then hold
// whole saves only: as many as were reported committed (one more when the kill came during a
// commit), all three parts of the newest save agreeing, and the newest mesh and labels intact.
// Two rounds in a row share a catalogue, so that a worker also opens and writes one that a
// kill left behind (then a fresh one: `check` reads every mesh, ~2.7 MB each).
TEST_P(CatalogueProcesses, ASaveKilledAtRandomMomentsLeavesTheCatalogueBeforeOrAfterIt) {
    constexpr int kRoundsPerCatalogue = 2;
    const bool pg = place_->postgres();
    const int rounds = pg ? 12 : 18;
    const unsigned seed = testSeed();
    std::cout << "[ seed     ] " << seed << " (LITHOSCAN_TEST_SEED=" << seed << " repeats the kill times)" << std::endl;
    RecordProperty("seed", std::to_string(seed));
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> killAfterMs(50, 1500);
    const std::size_t faces = data::faceCount(data::kDefaultGrid);

    int saved = 0;  // mesh versions in the catalogue after the previous round
    int roundsRun = 0, killedDuringSave = 0, committedUnreported = 0, savesKept = 0;
    for (int round = 1; round <= rounds && !HasFailure(); ++round) {
        ++roundsRun;
        if (round > 1 && (round - 1) % kRoundsPerCatalogue == 0) {
            savesKept += saved;
            saved = 0;
            place_.reset();
            place_ = std::make_unique<Place>(GetParam());
        }
        const int delay = killAfterMs(rng);
        SCOPED_TRACE("round " + std::to_string(round) + ": killed after " + std::to_string(delay) + " ms (seed " + std::to_string(seed) + ")");
        Worker worker({"store-loop", place_->location(), kInventory, "100000"});
        std::this_thread::sleep_for(std::chrono::milliseconds(delay));
        const bool wasRunning = worker.kill();
        const std::string out = worker.output();
        ASSERT_TRUE(wasRunning) << "the worker ended before it was killed:\n" << out;
        ASSERT_FALSE(hasLine(out, "error:")) << out;
        const int committed = static_cast<int>(lastNumber(out, "committed ").value_or(saved));
        const int saving = static_cast<int>(lastNumber(out, "saving ").value_or(saved));
        const bool duringSave = saving > committed;
        killedDuringSave += duringSave ? 1 : 0;
        place_->waitUntilNoSessions();

        Catalogue catalogue = place_->open();
        const CheckReport report = catalogue.check();
        EXPECT_TRUE(report.ok()) << "catalogue check after the kill:\n" << joined(report.problems);
        const ArtifactRow row = catalogue.artifact(kInventory);
        const int meshes = static_cast<int>(catalogue.meshVersions(row.id).size());
        EXPECT_TRUE(meshes == committed || (duringSave && meshes == committed + 1))
            << meshes << " mesh versions; the worker had reported " << committed << " saves committed"
            << (duringSave ? " and was in save " + std::to_string(saving) : std::string()) << ":\n" << out;
        committedUnreported += meshes == committed + 1 ? 1 : 0;
        const auto sets = catalogue.annotationSets(row.id);
        const std::size_t annotations = sets.empty() ? 0 : catalogue.annotationVersions(row.id, data::kAnnotationSet).size();
        EXPECT_EQ(report.meshesChecked, static_cast<std::size_t>(meshes)) << "check did not read every mesh";
        EXPECT_EQ(report.annotationVersionsChecked, annotations) << "check did not read every annotation version";
        EXPECT_EQ(annotations, static_cast<std::size_t>(meshes)) << "annotation versions and mesh versions of different saves";
        EXPECT_EQ(row.meta.notes, data::notesOf(meshes)) << "the notes of a different save than the newest mesh";
        if (meshes > 0) {
            ASSERT_TRUE(row.currentMesh.has_value());
            EXPECT_EQ(row.currentMesh->version, meshes);
            const TriMesh mesh = catalogue.loadMesh(row.id);
            ASSERT_EQ(mesh.n_faces(), faces);
            std::size_t wrongLabels = 0;
            for (auto f : mesh.faces())
                wrongLabels += mesh.faceLabel(f) != data::meshLabel(static_cast<std::size_t>(f.idx()), meshes) ? 1 : 0;
            EXPECT_EQ(wrongLabels, 0u) << "faces of the newest mesh whose label is not that of save " << meshes;
            EXPECT_FLOAT_EQ(mesh.point(*mesh.vertices_begin())[2], static_cast<float>(meshes * data::kLiftPerSave));
            const AnnotationSet set = catalogue.loadAnnotations(row.id, data::kAnnotationSet);
            EXPECT_EQ(set.faceLabels, data::annotationLabels(faces, meshes)) << "the newest annotation version is not that of save " << meshes;
        }
        saved = meshes;
    }
    std::cout << "[ rounds   ] " << roundsRun << " kills, " << killedDuringSave << " during a save, " << committedUnreported
              << " right after a commit the worker had not reported; " << savesKept + saved << " saves kept in "
              << (roundsRun + kRoundsPerCatalogue - 1) / kRoundsPerCatalogue << " catalogues" << std::endl;
    // A test whose kills all land outside the saves would prove nothing.
    if (!HasFailure()) {
        EXPECT_GE(killedDuringSave, rounds / 2) << "too few kills came during a save";
    }
}

// --- two processes editing the same artifact ----------------------------------------------------

// Two programs read row version V; A saves an edit based on V, then B does: B is refused with
// a message naming A, and A's change stands.
TEST_P(CatalogueProcesses, AStaleEditIsRefusedNamesWhoChangedItAndOverwritesNothing) {
    Worker readA({"read-version", place_->location(), kInventory});
    Worker readB({"read-version", place_->location(), kInventory});
    ASSERT_EQ(readA.wait(30), 0) << readA.output();
    ASSERT_EQ(readB.wait(30), 0) << readB.output();
    const long long v = lastNumber(readA.output(), "version ").value_or(-1);
    ASSERT_GT(v, 0) << readA.output();
    ASSERT_EQ(lastNumber(readB.output(), "version ").value_or(-1), v);

    Worker alice({"edit", place_->location(), kInventory, "notes", "alice was here", std::to_string(v), "--user", "alice"});
    ASSERT_EQ(alice.wait(30), 0) << alice.output();
    EXPECT_EQ(lastNumber(alice.output(), "ok ").value_or(-1), v + 1);

    Worker bob({"edit", place_->location(), kInventory, "notes", "bob was here", std::to_string(v), "--user", "bob"});
    EXPECT_EQ(bob.wait(30), kExitConflict) << bob.output();
    const std::string refusal = bob.output();
    EXPECT_TRUE(hasLine(refusal, "conflict: ")) << refusal;
    EXPECT_NE(refusal.find("alice"), std::string::npos) << "the refusal does not name who changed the artifact: " << refusal;
    EXPECT_NE(refusal.find("nothing was saved"), std::string::npos) << refusal;

    Catalogue catalogue = place_->open();
    const ArtifactRow row = catalogue.artifact(kInventory);
    EXPECT_EQ(row.meta.notes, "alice was here");
    EXPECT_EQ(row.rowVersion, v + 1);
    const auto edits = notesEdits(catalogue);
    ASSERT_EQ(edits.size(), 1u);
    EXPECT_EQ(edits[0].who, "alice");
    EXPECT_EQ(edits[0].newValue, "alice was here");
    EXPECT_TRUE(catalogue.check().ok());
}

// Two programs save an edit based on the same row version at the same moment: exactly one
// change lands, the other program is told of a conflict (on SQLite it may first wait for the
// winner's transaction, then be refused).
TEST_P(CatalogueProcesses, TwoSimultaneousEditsOfOneVersionMakeExactlyOneChange) {
    for (int attempt = 1; attempt <= 4; ++attempt) {
        SCOPED_TRACE("attempt " + std::to_string(attempt));
        std::int64_t v = 0;
        std::size_t editsBefore = 0;
        {
            Catalogue catalogue = place_->open();
            v = catalogue.artifact(kInventory).rowVersion;
            editsBefore = notesEdits(catalogue).size();
        }
        const auto go = place_->file("go-" + std::to_string(attempt));
        const std::string aliceValue = "alice " + std::to_string(attempt), bobValue = "bob " + std::to_string(attempt);
        Worker alice({"edit", place_->location(), kInventory, "notes", aliceValue, std::to_string(v), "--user", "alice", "--go-file",
                      go.string(), "--busy-timeout", "10000"});
        Worker bob({"edit", place_->location(), kInventory, "notes", bobValue, std::to_string(v), "--user", "bob", "--go-file",
                    go.string(), "--busy-timeout", "10000"});
        ASSERT_TRUE(alice.waitForLine("ready", 30)) << alice.output();
        ASSERT_TRUE(bob.waitForLine("ready", 30)) << bob.output();
        std::ofstream(go).put('\n');
        const int a = alice.wait(30), b = bob.wait(30);
        ASSERT_TRUE((a == 0 && b == kExitConflict) || (a == kExitConflict && b == 0))
            << "alice exited " << a << ":\n" << alice.output() << "bob exited " << b << ":\n" << bob.output();
        const std::string& winner = a == 0 ? aliceValue : bobValue;
        const std::string loser = a == 0 ? bob.output() : alice.output();
        EXPECT_NE(loser.find(a == 0 ? "alice" : "bob"), std::string::npos) << "the refusal does not name the winner: " << loser;

        Catalogue catalogue = place_->open();
        const ArtifactRow row = catalogue.artifact(kInventory);
        EXPECT_EQ(row.meta.notes, winner);
        EXPECT_EQ(row.rowVersion, v + 1);
        const auto edits = notesEdits(catalogue);
        ASSERT_EQ(edits.size(), editsBefore + 1) << "not exactly one change landed";
        EXPECT_EQ(edits.back().newValue, winner);
    }
}

// --- the second writer waits, up to its busy timeout (SQLite's busy handler, PostgreSQL's lock_timeout) ---

// A program holds the write lock for 2 s; an edit started meanwhile with a 10 s busy timeout waits
// and succeeds after the first program's commit, and the history shows both edits in order.
TEST_P(CatalogueProcesses, ASecondWriterWaitsForTheFirstAndThenSaves) {
    Worker holder({"hold-lock", place_->location(), kInventory, "2", "--value", "held", "--user", "holder"});
    ASSERT_TRUE(holder.waitForLine("locked", 30)) << holder.output();
    const auto started = Clock::now();
    Worker editor({"edit", place_->location(), kInventory, "notes", "waited", "0", "--busy-timeout", "10000", "--user", "editor"});
    const int code = editor.wait(30);
    const double took = secondsSince(started);
    // The holder prints "committing" before its COMMIT; the editor could not have ended before
    // that COMMIT, so the line is in the pipe by now.
    const std::string holderSoFar = holder.output();
    EXPECT_EQ(code, 0) << editor.output();
    EXPECT_TRUE(hasLine(holderSoFar, "committing")) << "the edit ended while the other program still held the lock:\n" << holderSoFar;
    EXPECT_GE(took, 1.5) << "the edit did not wait for the lock held for 2 s";
    EXPECT_EQ(holder.wait(30), 0) << holder.output();
    EXPECT_TRUE(hasLine(holder.output(), "released")) << holder.output();

    Catalogue catalogue = place_->open();
    EXPECT_EQ(catalogue.artifact(kInventory).meta.notes, "waited");
    const auto edits = notesEdits(catalogue);
    ASSERT_EQ(edits.size(), 2u);
    EXPECT_EQ(edits[0].who, "holder");
    EXPECT_EQ(edits[0].oldValue, data::notesOf(0));
    EXPECT_EQ(edits[0].newValue, "held");
    EXPECT_EQ(edits[1].who, "editor");
    EXPECT_EQ(edits[1].oldValue, "held");  // it saw the first edit: it ran after that commit
    EXPECT_EQ(edits[1].newValue, "waited");
}

// A program holds the write lock for 3 s; an edit that may wait only 300 ms gives up with Busy and
// a message saying another program is writing, and changes nothing.
TEST_P(CatalogueProcesses, AWriterThatCannotWaitLongEnoughIsToldAnotherProgramIsWriting) {
    std::int64_t v = 0;
    {
        Catalogue catalogue = place_->open();
        v = catalogue.artifact(kInventory).rowVersion;
    }
    Worker holder({"hold-lock", place_->location(), kInventory, "3", "--value", "held", "--user", "holder"});
    ASSERT_TRUE(holder.waitForLine("locked", 30)) << holder.output();
    Worker editor({"edit", place_->location(), kInventory, "notes", "impatient", "0", "--busy-timeout", "300", "--user", "impatient"});
    EXPECT_EQ(editor.wait(30), kExitBusy) << editor.output();
    EXPECT_TRUE(hasLine(editor.output(), "busy: ")) << editor.output();
    EXPECT_NE(editor.output().find("another program is writing"), std::string::npos) << editor.output();
    EXPECT_FALSE(hasLine(holder.output(), "committing")) << "the lock was released before the edit gave up";
    EXPECT_EQ(holder.wait(30), 0) << holder.output();

    Catalogue catalogue = place_->open();
    const ArtifactRow row = catalogue.artifact(kInventory);
    EXPECT_EQ(row.meta.notes, "held");
    EXPECT_EQ(row.rowVersion, v + 1);
    for (const HistoryEntry& h : catalogue.history(row.id)) EXPECT_NE(h.who, "impatient") << h.action << " " << h.newValue;
}

INSTANTIATE_TEST_SUITE_P(Engines, CatalogueProcesses, ::testing::Values(Engine::Sqlite, Engine::Postgres), engineName);

// --- PostgreSQL: the server ends the session -------------------------------------------------------

// The server ends the catalogue's session (pg_terminate_backend, as a restart or an administrator
// would): the next write fails with a DatabaseError about the connection, also half-way through a
// transaction, and after reconnecting everything saved before is there and nothing of the failed
// writes.
TEST_F(CatalogueProcessesPostgres, ASessionTheServerEndsIsReportedAndLosesNothingSaved) {
    const auto expectConnectionLost = [](const std::function<void()>& write, const char* what) {
        try {
            write();
            ADD_FAILURE() << what << " succeeded on a session the server had ended";
        } catch (const Busy& e) {
            ADD_FAILURE() << what << ": Busy instead of a lost connection: " << e.what();
        } catch (const DatabaseError& e) {
            const std::string message = e.what();
            EXPECT_NE(message.find("connection"), std::string::npos) << what << ": " << message;
            std::cout << "[ message  ] " << message << std::endl;
        } catch (const Error& e) {
            ADD_FAILURE() << what << ": not a DatabaseError: " << e.what();
        }
    };

    constexpr int kGrid = 20;
    std::int64_t id = 0, rowVersion = 0;
    {
        Catalogue catalogue = place_->open("curator");
        id = catalogue.artifact(kInventory).id;
        TriMesh mesh = data::gridMesh(kGrid);
        data::makeSave(mesh, 1);
        catalogue.storeMesh(id, mesh, "test");
        rowVersion = catalogue.editArtifact(id, {{"notes", "kept"}});
        ASSERT_GE(place_->terminateSessions(), 1);
        expectConnectionLost([&] { catalogue.editArtifact(id, {{"notes", "lost"}}); }, "an edit");
    }
    {
        Catalogue catalogue = place_->open("curator");
        expectConnectionLost(
            [&] {
                catalogue.transaction([&] {
                    catalogue.editArtifact(id, {{"notes", "half a transaction"}});
                    place_->terminateSessions();
                    TriMesh mesh = data::gridMesh(kGrid);
                    data::makeSave(mesh, 2);
                    catalogue.storeMesh(id, mesh, "test");
                });
            },
            "a transaction");
    }

    Catalogue catalogue = place_->open("curator");
    const ArtifactRow row = catalogue.artifact(kInventory);
    EXPECT_EQ(row.meta.notes, "kept");
    EXPECT_EQ(row.rowVersion, rowVersion);
    ASSERT_EQ(catalogue.meshVersions(id).size(), 1u);
    const TriMesh mesh = catalogue.loadMesh(id);
    ASSERT_EQ(mesh.n_faces(), data::faceCount(kGrid));
    for (auto f : mesh.faces()) ASSERT_EQ(mesh.faceLabel(f), data::meshLabel(static_cast<std::size_t>(f.idx()), 1));
    const CheckReport report = catalogue.check();
    EXPECT_TRUE(report.ok()) << joined(report.problems);
}
