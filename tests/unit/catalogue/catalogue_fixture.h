// The catalogue's tests run on both engines (issue 14): a fresh .lithocat in a scratch folder,
// and a fresh database on the PostgreSQL server that ctest starts (tests/support).
#pragma once

#include <optional>
#include <string>

#include <QSqlDatabase>
#include <QSqlError>
#include <QSqlQuery>

#include <gtest/gtest.h>

#include "catalogue/catalogue.h"
#include "support/test_databases.h"
#include "synthetic/stone_tool.h"
#include "test_support.h"

namespace lithoscan::test {

enum class Engine { Sqlite, Postgres };

inline std::string engineName(const ::testing::TestParamInfo<Engine>& info) {
    return info.param == Engine::Sqlite ? "SQLite" : "PostgreSQL";
}

class CatalogueTest : public ::testing::TestWithParam<Engine> {
protected:
    bool postgres() const { return GetParam() == Engine::Postgres; }

    // Where this test's catalogue lives (the database is made on first use).
    std::string location() {
        if (!postgres()) return (dir_ / "test.lithocat").string();
        if (!pg_) pg_.emplace();
        return pg_->url();
    }
    cat::Catalogue create(const cat::OpenOptions& o = {}) { return cat::Catalogue::create(location(), withUser(o)); }
    cat::Catalogue open(const cat::OpenOptions& o = {}) { return cat::Catalogue::open(location(), withUser(o)); }

    // Runs SQL on a connection of its own, beside the catalogue's (to damage or inspect it).
    void rawExec(const std::string& sql, const QVariantList& values = {}) {
        const std::string where = location();  // makes the PostgreSQL database on first use
        const QString name = QStringLiteral("raw-%1").arg(++rawCounter_);
        {
            QSqlDatabase db;
            if (postgres()) {
                db = pg_->addConnection(name);
            } else {
                db = QSqlDatabase::addDatabase("QSQLITE", name);
                db.setDatabaseName(QString::fromStdString(where));
            }
            ASSERT_TRUE(db.open()) << db.lastError().text().toStdString();
            QSqlQuery q(db);
            if (values.isEmpty()) {
                // PostgreSQL cannot prepare DDL.
                ASSERT_TRUE(q.exec(QString::fromStdString(sql))) << q.lastError().text().toStdString();
            } else {
                ASSERT_TRUE(q.prepare(QString::fromStdString(sql))) << q.lastError().text().toStdString();
                for (const QVariant& v : values) q.addBindValue(v);
                ASSERT_TRUE(q.exec()) << q.lastError().text().toStdString();
            }
            db.close();
        }
        QSqlDatabase::removeDatabase(name);
    }

    const ScratchDir& dir() const { return dir_; }

private:
    static cat::OpenOptions withUser(cat::OpenOptions o) {
        if (o.user.empty()) o.user = "tester";
        return o;
    }
    ScratchDir dir_;
    std::optional<FreshPostgresDatabase> pg_;
    int rawCounter_ = 0;
};

// A knapped hand axe whose faces carry their scar ids (ground truth of core/synthetic).
inline IndexedMesh labelledTool(std::uint64_t seed = 3) {
    synth::ToolOptions o;
    o.type = synth::ToolType::Handaxe;
    o.seed = seed;
    o.targetEdge = 2.0;
    return std::move(synth::makeStoneTool(o).mesh);
}

}  // namespace lithoscan::test
