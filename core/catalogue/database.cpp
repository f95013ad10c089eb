// The catalogue's connection over Qt SQL (database.h).
//
// SQLite: WAL journal (readers never block the writer, and a killed writer leaves the last
// committed state: https://sqlite.org/wal.html), synchronous=FULL (a commit is on the disk when
// it returns), foreign keys on (off by default in SQLite), a busy timeout so that a second
// writer waits. PostgreSQL: Qt's QPSQL driver over libpq, a unix-socket folder or TCP, with a
// connect timeout so that a server that is down is reported in seconds, not minutes.
#include "catalogue/database.h"
#include "catalogue/wal_checkpointer.h"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <QDateTime>
#include <QSqlDriver>
#include <QSqlError>
#include <QUrl>
#include <QUrlQuery>

namespace lithoscan::cat::db {
namespace {

std::atomic<int> connectionCounter{0};

bool startsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

void replaceAll(std::string& s, const std::string& from, const std::string& to) {
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
}

// True when the file starts with SQLite's magic header (https://sqlite.org/fileformat.html);
// an empty file is an empty database to SQLite, so it counts as one and fails later as "not a
// catalogue".
bool looksLikeSqlite(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    char magic[16] = {};
    in.read(magic, sizeof magic);
    if (in.gcount() == 0) return true;
    return in.gcount() == 16 && std::memcmp(magic, "SQLite format 3", 16) == 0;
}

}  // namespace

QString qstr(const std::string& s) { return QString::fromStdString(s); }
std::string str(const QVariant& v) { return v.toString().toStdString(); }

QString nowUtc() { return QDateTime::currentDateTimeUtc().toString(Qt::ISODateWithMs); }

Location parseLocation(const std::string& location) {
    Location loc;
    if (!Catalogue::isServerLocation(location)) {
        if (location.empty()) throw InvalidArgument("no catalogue given: name a .lithocat file or a postgresql:// URL");
        loc.engine = Engine::Sqlite;
        loc.path = location;
        loc.display = location;
        return loc;
    }
    const QUrl url(qstr(location), QUrl::StrictMode);
    if (!url.isValid()) throw InvalidArgument("'" + location + "' is not a valid PostgreSQL URL: " + url.errorString().toStdString());
    loc.engine = Engine::Postgres;
    loc.user = url.userName().toStdString();
    loc.password = url.password().toStdString();
    loc.host = url.host().toStdString();
    loc.port = url.port(5432);
    loc.database = url.path().mid(1).toStdString();
    const QUrlQuery query(url);
    if (query.hasQueryItem("host")) loc.socketFolder = query.queryItemValue("host", QUrl::FullyDecoded).toStdString();
    if (query.hasQueryItem("port")) loc.port = query.queryItemValue("port").toInt();
    if (loc.database.empty()) throw InvalidArgument("'" + location + "' names no database: postgresql://USER@HOST/DATABASE");
    if (loc.host.empty() && loc.socketFolder.empty()) loc.host = "localhost";
    QUrl shown = url;
    shown.setPassword({});
    loc.display = shown.toString().toStdString();
    return loc;
}

Connection::Connection(const Location& where, const OpenOptions& options, bool mustExist) : where_(where) {
    name_ = QStringLiteral("lithoscan-catalogue-%1").arg(connectionCounter.fetch_add(1));
    readOnly_ = options.readOnly;
    const char* driver = where_.engine == Engine::Sqlite ? "QSQLITE" : "QPSQL";
    if (!QSqlDatabase::isDriverAvailable(driver)) {
        throw DatabaseError(std::string("Qt's ") + driver + " driver is not installed (Debian package " +
                            (where_.engine == Engine::Sqlite ? "libqt6sql6-sqlite" : "libqt6sql6-psql") + ")");
    }
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(driver, name_);
        if (where_.engine == Engine::Sqlite) {
            const std::filesystem::path path(where_.path);
            std::error_code ec;
            const bool exists = std::filesystem::exists(path, ec);
            if (mustExist && !exists) throw DatabaseError("no catalogue at " + where_.path + " (make one with `catalogue create`)");
            if (!mustExist && exists) throw DatabaseError(where_.path + " exists already: open it, or choose a new file name");
            if (exists && !std::filesystem::is_regular_file(path, ec))
                throw DatabaseError(where_.path + " is not a catalogue file (it is a folder or a device)");
            if (exists && !looksLikeSqlite(path))
                throw DatabaseError(where_.path + " is not a Lithoscan catalogue (not an SQLite file)");
            if (!exists) {
                const auto parent = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
                if (!std::filesystem::is_directory(parent, ec))
                    throw DatabaseError("cannot create " + where_.path + ": the folder " + parent.string() + " does not exist");
            }
            // Without write permission the catalogue is opened read-only rather than refused.
            if (exists && ::access(where_.path.c_str(), W_OK) != 0) readOnly_ = true;
            db.setDatabaseName(qstr(where_.path));
            QString connectOptions = QStringLiteral("QSQLITE_BUSY_TIMEOUT=%1").arg(options.busyTimeoutMs);
            if (readOnly_) connectOptions += QStringLiteral(";QSQLITE_OPEN_READONLY");
            db.setConnectOptions(connectOptions);
        } else {
            db.setHostName(qstr(where_.socketFolder.empty() ? where_.host : where_.socketFolder));
            db.setPort(where_.port);
            db.setUserName(qstr(where_.user));
            db.setPassword(qstr(where_.password));
            db.setDatabaseName(qstr(where_.database));
            db.setConnectOptions(QStringLiteral("connect_timeout=5"));
        }
        if (!db.open()) {
            const std::string cause = db.lastError().text().trimmed().toStdString();
            db = QSqlDatabase();
            QSqlDatabase::removeDatabase(name_);
            if (where_.engine == Engine::Postgres) {
                std::string hint;
                if (cause.find("password") != std::string::npos) hint = " (the user name or password is wrong)";
                else if (cause.find("does not exist") != std::string::npos) hint = " (the database does not exist: create it on the server first)";
                else if (cause.find("connect") != std::string::npos || cause.find("server") != std::string::npos)
                    hint = " (is the server running and reachable?)";
                throw DatabaseError("cannot open the catalogue " + where_.display + hint + ": " + cause);
            }
            throw DatabaseError("cannot open the catalogue " + where_.display + ": " + cause);
        }
    }
    if (where_.engine == Engine::Sqlite) {
        execDirect("PRAGMA foreign_keys = ON", "turning on foreign keys");
        if (!readOnly_) {
            execDirect("PRAGMA journal_mode = WAL", "turning on the write-ahead log");
            execDirect("PRAGMA synchronous = FULL", "setting synchronous writes");
            // The log is copied into the file by a thread of its own after each commit, not
            // inside the commit (wal_checkpointer.h).
            execDirect("PRAGMA wal_autocheckpoint = 0", "moving the checkpoint out of the commit");
            checkpointer_ = std::make_unique<WalCheckpointer>(where_.path, options.busyTimeoutMs);
        }
    } else {
        execDirect("SET client_min_messages = WARNING", "quieting the server's notices");
        // A writer waits for another's row lock as long as SQLite's busy timeout, not forever.
        execDirect("SET lock_timeout = " + std::to_string(std::max(1, options.busyTimeoutMs)), "setting the lock timeout");  // 0 would mean never
        if (readOnly_) execDirect("SET default_transaction_read_only = on", "opening read-only");
    }
}

Connection::~Connection() {
    if (depth_ > 0) rollback();
    checkpointer_.reset();  // the last checkpoint, before the connection closes
    {
        QSqlDatabase db = QSqlDatabase::database(name_, false);
        if (db.isValid()) db.close();
    }
    QSqlDatabase::removeDatabase(name_);
}

std::string Connection::translate(const std::string& sql) const {
    std::string s = sql;
    const bool pg = where_.engine == Engine::Postgres;
    replaceAll(s, "{pk}", pg ? "BIGSERIAL PRIMARY KEY" : "INTEGER PRIMARY KEY AUTOINCREMENT");
    replaceAll(s, "{blob}", pg ? "BYTEA" : "BLOB");
    replaceAll(s, "{double}", pg ? "DOUBLE PRECISION" : "REAL");
    replaceAll(s, "{forupdate}", pg ? " FOR UPDATE" : "");
    return s;
}

QSqlQuery Connection::prepare(const std::string& sql) {
    QSqlQuery q(database());
    q.setForwardOnly(true);
    if (!q.prepare(qstr(translate(sql)))) fail(q.lastError(), "preparing a statement");
    return q;
}

void Connection::exec(QSqlQuery& query, const std::string& what) {
    if (!query.exec()) fail(query.lastError(), what);
}

QSqlQuery Connection::run(const std::string& sql, const QVariantList& values, const std::string& what) {
    QSqlQuery q = prepare(sql);
    for (const QVariant& v : values) q.addBindValue(v);
    exec(q, what);
    return q;
}

QVariant Connection::scalar(const std::string& sql, const QVariantList& values, const std::string& what) {
    QSqlQuery q = run(sql, values, what);
    return q.next() ? q.value(0) : QVariant();
}

void Connection::execDirect(const std::string& sql, const std::string& what) {
    QSqlQuery q(database());
    if (!q.exec(qstr(translate(sql)))) fail(q.lastError(), what);
}

void Connection::requireWritable(const std::string& what) const {
    if (readOnly_) throw DatabaseError("the catalogue " + where_.display + " is open read-only: cannot " + what);
}

void Connection::begin(const std::string& what) {
    if (depth_++ > 0) return;
    try {
        execDirect(where_.engine == Engine::Sqlite && !readOnly_ ? "BEGIN IMMEDIATE" : "BEGIN", what);
    } catch (...) {
        depth_ = 0;
        throw;
    }
}

void Connection::commit(const std::string& what) {
    if (depth_ <= 0) return;
    if (--depth_ > 0) return;
    try {
        execDirect("COMMIT", what);
    } catch (...) {
        depth_ = 1;
        rollback();
        throw;
    }
    if (checkpointer_) checkpointer_->request();
}

void Connection::drainCheckpoints() {
    if (checkpointer_) checkpointer_->drain();
}

void Connection::rollback() noexcept {
    if (depth_ <= 0) return;
    depth_ = 0;
    QSqlQuery q(database());
    q.exec(QStringLiteral("ROLLBACK"));
}

void Connection::fail(const QSqlError& error, const std::string& what) const {
    failNative(error.nativeErrorCode().toStdString(), error.text().trimmed().toStdString(), what);
}

void Connection::failNative(const std::string& code, const std::string& text, const std::string& what) const {
    const std::string prefix = what + " in " + where_.display + ": ";
    if (where_.engine == Engine::Sqlite) {
        // SQLite's primary result codes (https://sqlite.org/rescode.html); extended codes keep
        // the primary one in their low byte.
        const int primary = code.empty() ? -1 : (std::atoi(code.c_str()) & 0xff);
        switch (primary) {
        case 5:  // SQLITE_BUSY
        case 6:  // SQLITE_LOCKED
            throw Busy(prefix + "another program is writing to the catalogue and did not finish in time; try again");
        case 8:  // SQLITE_READONLY
            throw DatabaseError(prefix + "the catalogue is read-only");
        case 13:  // SQLITE_FULL
            throw DatabaseError(prefix + "the disk is full; nothing of this change was saved");
        case 10:  // SQLITE_IOERR
            throw DatabaseError(prefix + "the disk reported an I/O error (" + text + "); nothing of this change was saved");
        case 11:  // SQLITE_CORRUPT
        case 26:  // SQLITE_NOTADB
            throw DatabaseError(prefix + "the catalogue file is damaged or not a catalogue (" + text + ")");
        case 19:  // SQLITE_CONSTRAINT
            throw Conflict(prefix + text);
        default:
            break;
        }
    } else {
        // SQLSTATE classes (PostgreSQL appendix A).
        if (startsWith(code, "23")) throw Conflict(prefix + text);
        if (code == "40001" || code == "40P01") throw Busy(prefix + "another user's change got in the way; try again (" + text + ")");
        if (code == "55P03") throw Busy(prefix + "another program is writing to this artifact and did not finish in time; try again");
        if (code == "25006") throw DatabaseError(prefix + "the catalogue is open read-only");
        if (code == "53100") throw DatabaseError(prefix + "the server's disk is full; nothing of this change was saved");
        if (startsWith(code, "08") || code == "57P01" || text.find("server closed the connection") != std::string::npos ||
            text.find("no connection to the server") != std::string::npos)
            throw DatabaseError(prefix + "the connection to the server was lost; nothing of this change was saved (" + text + ")");
    }
    throw DatabaseError(prefix + text);
}

}  // namespace lithoscan::cat::db
