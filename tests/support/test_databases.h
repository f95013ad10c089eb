// PostgreSQL for the catalogue's tests: the server that ctest starts (fixture "postgres",
// tests/support/PostgresFixture.cmake) and a fresh database per test on it.
//
//   lithoscan::test::FreshPostgresDatabase db;   // CREATE DATABASE t_<pid>_<n>_<random>
//   Catalogue catalogue(db.url());               // postgresql://lithoscan@localhost:PORT/t_...?host=SOCKETDIR
//                                                // ... DROP DATABASE ... WITH (FORCE) at scope exit
//
// A missing server fails the test (it never skips): a green run must mean PostgreSQL was tested.
//
// Qt 6.4 loads the QPSQL plugin without a QCoreApplication (checked by test_pg_harness, which has
// none), so tests using only QSqlDatabase need no special main.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include <QSqlDatabase>
#include <QSqlError>
#include <QSqlQuery>
#include <QString>

#include <gtest/gtest.h>

namespace lithoscan::test {

// Thrown (after the test has been marked failed) when a test cannot have its database; gtest
// catches it and ends that test, which an ASSERT cannot do from a function returning a value.
class PostgresUnavailable : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Where the test server listens, from $LITHOSCAN_TEST_PG_DIR/server.env.
struct PostgresServer {
    std::string socketDir;  // unix socket folder; QSqlDatabase takes it as the host name
    int port = 0;           // TCP port on 127.0.0.1, also the socket's number
    std::string user;       // superuser, trusted over the socket without a password
};

namespace detail {

[[noreturn]] inline void failNoServer(const std::string& why) {
    const std::string message =
        "PostgreSQL test server not running: run the tests through ctest, or "
        "`tests/support/pg_test_server.sh start DIR` and set LITHOSCAN_TEST_PG_DIR (" + why + ")";
    ADD_FAILURE() << message;
    throw PostgresUnavailable("test stopped: no PostgreSQL test server (see the failure above)");
}

[[noreturn]] inline void failDatabase(const std::string& message) {
    ADD_FAILURE() << message;
    throw PostgresUnavailable("test stopped: " + message);
}

inline std::string serverDir() {
    const char* dir = std::getenv("LITHOSCAN_TEST_PG_DIR");
    if (dir == nullptr || *dir == '\0') failNoServer("LITHOSCAN_TEST_PG_DIR is not set");
    return dir;
}

inline std::string readServerFile(const std::string& name) {
    const std::string path = serverDir() + "/" + name;
    std::ifstream in(path);
    if (!in) failNoServer(path + " does not exist");
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

// Percent-encoding for the URL's user, password and query value. '/' stays as it is in the
// host= value, matching what pg_test_server.sh writes (libpq accepts it unencoded there).
inline std::string urlEncode(const std::string& s, bool keepSlash) {
    static const char hex[] = "0123456789ABCDEF";
    std::string out;
    for (unsigned char c : s) {
        const bool unreserved = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                                c == '-' || c == '.' || c == '_' || c == '~' || (keepSlash && c == '/');
        if (unreserved) {
            out += static_cast<char>(c);
        } else {
            out += '%';
            out += hex[c >> 4];
            out += hex[c & 0xF];
        }
    }
    return out;
}

inline std::string socketUrl(const PostgresServer& server, const std::string& database) {
    return "postgresql://" + urlEncode(server.user, false) + "@localhost:" + std::to_string(server.port) + "/" +
           database + "?host=" + urlEncode(server.socketDir, true);
}

// Runs work on a fresh superuser connection to the `postgres` database. Qt keeps connections in
// a global registry by name: the name is unique per call, and removeDatabase runs only after
// every QSqlDatabase/QSqlQuery copy is gone (else Qt warns "connection ... still in use").
inline void withAdminConnection(const PostgresServer& server, const std::string& purpose,
                                const std::function<void(QSqlDatabase&)>& work) {
    static std::atomic<unsigned> counter{0};
    const QString name = QString::fromStdString("lithoscan_test_pg_" + purpose + "_" + std::to_string(getpid()) + "_" +
                                                std::to_string(counter++));
    std::string error;
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QPSQL"), name);
        if (!db.isValid()) {
            error = "Qt's QPSQL driver is not available: install libqt6sql6-psql";
        } else {
            db.setHostName(QString::fromStdString(server.socketDir));
            db.setPort(server.port);
            db.setUserName(QString::fromStdString(server.user));
            db.setDatabaseName(QStringLiteral("postgres"));
            if (!db.open()) {
                error = "cannot connect to the PostgreSQL test server in " + server.socketDir + ": " +
                        db.lastError().text().toStdString();
            } else {
                try {
                    work(db);
                } catch (const PostgresUnavailable& e) {
                    error = e.what();
                }
                db.close();
            }
        }
    }
    QSqlDatabase::removeDatabase(name);
    if (!error.empty()) failDatabase(error);
}

}  // namespace detail

// The running test server; fails the test when there is none.
inline PostgresServer postgresServer() {
    std::istringstream env(detail::readServerFile("server.env"));
    PostgresServer server;
    for (std::string line; std::getline(env, line);) {
        const auto eq = line.find('=');
        if (eq == std::string::npos) continue;
        const std::string key = line.substr(0, eq), value = line.substr(eq + 1);
        if (key == "PGHOST_DIR") server.socketDir = value;
        else if (key == "PGPORT") server.port = std::atoi(value.c_str());
        else if (key == "PGUSER") server.user = value;
    }
    if (server.socketDir.empty() || server.port <= 0 || server.user.empty())
        detail::failNoServer(detail::serverDir() + "/server.env lacks PGHOST_DIR, PGPORT or PGUSER");
    return server;
}

// postgresql://lithoscan@localhost:PORT/postgres?host=SOCKETDIR: the server's maintenance database,
// as the catalogue's URL form (the host= folder means the unix socket in it).
inline std::string postgresServerUrl() {
    std::string url = detail::readServerFile("url");
    while (!url.empty() && (url.back() == '\n' || url.back() == '\r' || url.back() == ' ')) url.pop_back();
    if (url.empty()) detail::failNoServer(detail::serverDir() + "/url is empty");
    return url;
}

// A URL over TCP to 127.0.0.1, where the server asks for a password (scram-sha-256). The role
// lithoscan_pw with password "secret" exists; the superuser has no password, so it cannot log in here.
inline std::string passwordServerUrl(const std::string& user, const std::string& password,
                                     const std::string& database = "postgres") {
    const PostgresServer server = postgresServer();
    return "postgresql://" + detail::urlEncode(user, false) + ":" + detail::urlEncode(password, false) +
           "@127.0.0.1:" + std::to_string(server.port) + "/" + database;
}

// A free TCP port on 127.0.0.1 at the time of the call: the kernel hands out an unused port for a
// socket bound to port 0, and nothing listens on it once the socket is closed. (Another process
// could take it afterwards, but only as a listener on the same ephemeral port, which is unlikely.)
inline int unusedLocalPort() {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd < 0) detail::failDatabase("socket() failed while looking for an unused port");
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    address.sin_port = 0;
    socklen_t length = sizeof(address);
    const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0 &&
                    ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) == 0;
    ::close(fd);
    if (!ok) detail::failDatabase("bind() failed while looking for an unused port");
    return ntohs(address.sin_port);
}

// A URL of a server that is down: 127.0.0.1 on a port where nothing listens. Needs no test server.
inline std::string unreachableServerUrl() {
    return "postgresql://lithoscan@127.0.0.1:" + std::to_string(unusedLocalPort()) + "/postgres";
}

// A database of its own for one test, on the test server, dropped at scope exit. Declare it before
// whatever connects to it: the drop ends open sessions (WITH (FORCE)), so a catalogue that outlives
// it loses its connection.
class FreshPostgresDatabase {
public:
    FreshPostgresDatabase() : server_(postgresServer()), name_(uniqueName()) {
        detail::withAdminConnection(server_, "create", [this](QSqlDatabase& db) {
            QSqlQuery query(db);
            if (!query.exec(QString::fromStdString("CREATE DATABASE " + name_)))
                throw PostgresUnavailable("CREATE DATABASE " + name_ + " failed: " +
                                          query.lastError().text().toStdString());
        });
    }

    ~FreshPostgresDatabase() {
        // A failed drop leaves a database behind on a server that is thrown away anyway: report it,
        // never throw from a destructor.
        try {
            detail::withAdminConnection(server_, "drop", [this](QSqlDatabase& db) {
                QSqlQuery query(db);
                if (!query.exec(QString::fromStdString("DROP DATABASE IF EXISTS " + name_ + " WITH (FORCE)")))
                    throw PostgresUnavailable("DROP DATABASE " + name_ + " failed: " +
                                              query.lastError().text().toStdString());
            });
        } catch (const PostgresUnavailable&) {
            // already reported as a failure by failDatabase
        } catch (const std::exception& e) {
            ADD_FAILURE() << e.what();
        }
    }

    FreshPostgresDatabase(const FreshPostgresDatabase&) = delete;
    FreshPostgresDatabase& operator=(const FreshPostgresDatabase&) = delete;

    // postgresql://lithoscan@localhost:PORT/NAME?host=SOCKETDIR
    std::string url() const { return detail::socketUrl(server_, name_); }
    const std::string& name() const { return name_; }
    const PostgresServer& server() const { return server_; }

    // For tests that talk to the database through Qt directly: a connection named connectionName
    // (not yet open). Remove it with QSqlDatabase::removeDatabase once every copy is out of scope.
    QSqlDatabase addConnection(const QString& connectionName) const {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QPSQL"), connectionName);
        db.setHostName(QString::fromStdString(server_.socketDir));
        db.setPort(server_.port);
        db.setUserName(QString::fromStdString(server_.user));
        db.setDatabaseName(QString::fromStdString(name_));
        return db;
    }

private:
    // Unique across parallel test processes (pid), within one (counter), and across runs that reuse
    // a server whose pids wrapped (random). Lower case and digits only: no quoting needed.
    static std::string uniqueName() {
        static std::atomic<unsigned> counter{0};
        std::random_device rd;
        std::ostringstream name;
        name << "t_" << getpid() << "_" << counter++ << "_" << std::hex << (rd() & 0xFFFFFFu);
        return name.str();
    }

    PostgresServer server_;
    std::string name_;
};

}  // namespace lithoscan::test
