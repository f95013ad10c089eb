// The catalogue's one code path over two engines (internal to core/catalogue): where a
// catalogue is (a file path or a PostgreSQL URL), a Qt SQL connection of its own, statements
// written once with a few dialect words substituted, transactions, and Qt's errors turned into
// the catalogue's (catalogue_errors.h) with words a curator can act on.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include <QSqlDatabase>
#include <QSqlQuery>
#include <QString>
#include <QVariant>

#include "catalogue/catalogue.h"

namespace lithoscan::cat::db {

class WalCheckpointer;

enum class Engine { Sqlite, Postgres };

struct Location {
    Engine engine = Engine::Sqlite;
    std::string path;  // SQLite
    std::string user, password, host, socketFolder, database;
    int port = 5432;
    std::string display;  // for messages: the path, or the URL without its password
};

// InvalidArgument for a URL that cannot be a PostgreSQL location.
Location parseLocation(const std::string& location);

class Connection {
public:
    // Opens the connection; throws DatabaseError naming the location and the cause (no such
    // file, not an SQLite file, server down, password refused). `mustExist` for open().
    Connection(const Location& where, const OpenOptions& options, bool mustExist);
    ~Connection();
    Connection(const Connection&) = delete;
    Connection& operator=(const Connection&) = delete;

    Engine engine() const noexcept { return where_.engine; }
    const Location& location() const noexcept { return where_; }
    bool readOnly() const noexcept { return readOnly_; }
    QSqlDatabase database() const { return QSqlDatabase::database(name_, false); }

    // A prepared statement. Dialect words: {pk} (an auto-increment 64-bit key), {blob},
    // {double}, {forupdate} (row lock of PostgreSQL; empty on SQLite, whose write transaction
    // locks the file).
    QSqlQuery prepare(const std::string& sql);
    // Executes; throws the mapped error with `what` (e.g. "storing the mesh of 2026-LS-0001").
    void exec(QSqlQuery& query, const std::string& what);
    // Prepares, binds in order, executes.
    QSqlQuery run(const std::string& sql, const QVariantList& values, const std::string& what);
    // The first column of the first row, or an invalid QVariant when there is no row.
    QVariant scalar(const std::string& sql, const QVariantList& values, const std::string& what);
    // Executes a statement without parameters (DDL).
    void execDirect(const std::string& sql, const std::string& what);

    // Transactions nest by counting: only the outermost begins and commits. A write transaction
    // on SQLite is BEGIN IMMEDIATE, so a second writer waits in the busy handler at its start
    // rather than failing half-way.
    void begin(const std::string& what);
    void commit(const std::string& what);
    void rollback() noexcept;
    int depth() const noexcept { return depth_; }

    // Waits until the background checkpoint has copied the log into the file (SQLite; nothing
    // on PostgreSQL): before copying the file, and for tests.
    void drainCheckpoints();

    // Refuses a write on a read-only catalogue with a clear message.
    void requireWritable(const std::string& what) const;

    // The statement with this engine's dialect words.
    std::string translate(const std::string& sql) const;
    // Throws the catalogue error for an engine's native error code (SQLite result code or
    // SQLSTATE) and message, as for Qt's errors; for statements that bypass Qt (pg_binary.h).
    [[noreturn]] void failNative(const std::string& code, const std::string& text, const std::string& what) const;

private:
    [[noreturn]] void fail(const QSqlError& error, const std::string& what) const;

    Location where_;
    QString name_;
    bool readOnly_ = false;
    int depth_ = 0;
    std::unique_ptr<WalCheckpointer> checkpointer_;  // SQLite, writable: the log copied in the background
};

// Current time as ISO 8601 UTC with milliseconds.
QString nowUtc();
QString qstr(const std::string& s);
// A 64-bit id as a bound value (QVariant has no constructor from std::int64_t on every platform).
inline QVariant id64(std::int64_t v) { return QVariant::fromValue<qlonglong>(v); }
std::string str(const QVariant& v);

}  // namespace lithoscan::cat::db
