// The PostgreSQL test harness itself: a fresh database works through Qt's QPSQL driver and is
// gone afterwards, passwords are checked over TCP, and the "down" URL is really down.
// This executable has no QCoreApplication on purpose: it shows that QSqlDatabase works without one.
#include "support/test_databases.h"

#include <QByteArray>
#include <QCoreApplication>
#include <QSqlDatabase>
#include <QSqlError>
#include <QSqlQuery>
#include <QVariant>

#include <cstdint>
#include <random>

#include <gtest/gtest.h>

namespace {

using lithoscan::test::FreshPostgresDatabase;
using lithoscan::test::PostgresServer;

// Counts databases called `name` on the server, over a separate connection.
int databasesNamed(const PostgresServer& server, const std::string& name) {
    int count = -1;
    const QString connection = QStringLiteral("pg_harness_count");
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QPSQL"), connection);
        db.setHostName(QString::fromStdString(server.socketDir));
        db.setPort(server.port);
        db.setUserName(QString::fromStdString(server.user));
        db.setDatabaseName(QStringLiteral("postgres"));
        EXPECT_TRUE(db.open()) << db.lastError().text().toStdString();
        QSqlQuery query(db);
        query.prepare(QStringLiteral("SELECT count(*) FROM pg_database WHERE datname = ?"));
        query.addBindValue(QString::fromStdString(name));
        if (query.exec() && query.next()) count = query.value(0).toInt();
    }
    QSqlDatabase::removeDatabase(connection);
    return count;
}

// Opens a TCP connection to 127.0.0.1 as `user`; returns whether it succeeded and the error text.
bool openOverTcp(int port, const QString& user, const QString& password, QString* error) {
    const QString connection = QStringLiteral("pg_harness_tcp");
    bool opened = false;
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QPSQL"), connection);
        db.setHostName(QStringLiteral("127.0.0.1"));
        db.setPort(port);
        db.setUserName(user);
        db.setPassword(password);
        db.setDatabaseName(QStringLiteral("postgres"));
        // Keeps the unreachable case quick if a firewall drops packets instead of refusing.
        db.setConnectOptions(QStringLiteral("connect_timeout=5"));
        opened = db.open();
        *error = db.lastError().text();
        db.close();
    }
    QSqlDatabase::removeDatabase(connection);
    return opened;
}

TEST(PgHarness, FreshDatabaseRoundTripsBlobAndIsDroppedAfterwards) {
    EXPECT_EQ(QCoreApplication::instance(), nullptr);
    std::string name;
    PostgresServer server;
    {
        FreshPostgresDatabase fresh;
        name = fresh.name();
        server = fresh.server();
        EXPECT_EQ(fresh.url(), "postgresql://lithoscan@localhost:" + std::to_string(server.port) + "/" + name +
                                   "?host=" + server.socketDir);
        EXPECT_EQ(lithoscan::test::postgresServerUrl(),
                  "postgresql://lithoscan@localhost:" + std::to_string(server.port) + "/postgres?host=" +
                      server.socketDir);
        EXPECT_EQ(databasesNamed(server, name), 1);

        // 1 MB of every byte value, zeros included, which text-based escaping gets wrong first.
        QByteArray blob(1 << 20, '\0');
        std::mt19937 random(42);
        for (auto& byte : blob) byte = static_cast<char>(random() & 0xFF);

        const QString connection = QStringLiteral("pg_harness_blob");
        {
            QSqlDatabase db = fresh.addConnection(connection);
            ASSERT_TRUE(db.open()) << db.lastError().text().toStdString();
            QSqlQuery query(db);
            ASSERT_TRUE(query.exec(QStringLiteral("CREATE TABLE blobs (id INTEGER PRIMARY KEY, data BYTEA NOT NULL)")))
                << query.lastError().text().toStdString();
            ASSERT_TRUE(query.prepare(QStringLiteral("INSERT INTO blobs (id, data) VALUES (?, ?)")));
            query.addBindValue(1);
            query.addBindValue(blob);
            ASSERT_TRUE(query.exec()) << query.lastError().text().toStdString();
            ASSERT_TRUE(query.exec(QStringLiteral("SELECT data, octet_length(data) FROM blobs WHERE id = 1")));
            ASSERT_TRUE(query.next());
            EXPECT_EQ(query.value(1).toInt(), blob.size());
            const QByteArray back = query.value(0).toByteArray();
            EXPECT_EQ(back.size(), blob.size());
            EXPECT_TRUE(back == blob);
        }
        QSqlDatabase::removeDatabase(connection);
    }
    EXPECT_EQ(databasesNamed(server, name), 0);
}

TEST(PgHarness, FreshDatabasesAreDistinct) {
    FreshPostgresDatabase a;
    FreshPostgresDatabase b;
    EXPECT_NE(a.name(), b.name());
    EXPECT_NE(a.url(), b.url());
}

TEST(PgHarness, PasswordIsCheckedOverTcp) {
    const PostgresServer server = lithoscan::test::postgresServer();
    QString error;
    EXPECT_TRUE(openOverTcp(server.port, QStringLiteral("lithoscan_pw"), QStringLiteral("secret"), &error))
        << error.toStdString();
    EXPECT_FALSE(openOverTcp(server.port, QStringLiteral("lithoscan_pw"), QStringLiteral("wrong"), &error));
    EXPECT_TRUE(error.contains(QStringLiteral("password authentication failed"))) << error.toStdString();
    // The superuser is trusted on the socket only, not over TCP.
    EXPECT_FALSE(openOverTcp(server.port, QStringLiteral("lithoscan"), QString(), &error));
    EXPECT_EQ(lithoscan::test::passwordServerUrl("lithoscan_pw", "p@ss:word/"),
              "postgresql://lithoscan_pw:p%40ss%3Aword%2F@127.0.0.1:" + std::to_string(server.port) + "/postgres");
}

TEST(PgHarness, UnreachableServerFailsToOpen) {
    const std::string url = lithoscan::test::unreachableServerUrl();
    const std::string prefix = "postgresql://lithoscan@127.0.0.1:";
    ASSERT_EQ(url.rfind(prefix, 0), 0u) << url;
    const int port = std::stoi(url.substr(prefix.size()));
    QString error;
    EXPECT_FALSE(openOverTcp(port, QStringLiteral("lithoscan"), QString(), &error));
    EXPECT_FALSE(error.isEmpty());
}

}  // namespace
