// PostgreSQL's binary protocol for the catalogue's large values (issue 14). Qt's QPSQL driver
// sends every bound value as text and inlines a bytea as hex, so a 16 MB mesh travels as a
// 32 MB statement (1 s to store), and reads it back as hex text. libpq's PQexecParams sends a
// parameter in binary and returns results in binary: the blob's bytes as they are. Statements
// go through the libpq connection Qt itself opened (QSqlDriver::handle()), so they run inside
// the catalogue's transaction and see its row locks; errors become the catalogue's, as Qt's do
// (Connection::failNative).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include <QVariantList>

#include "catalogue/database.h"

namespace lithoscan::cat::db {

// A result in binary format; keeps libpq's memory alive for the views it hands out.
class PgBinaryResult {
public:
    PgBinaryResult();
    ~PgBinaryResult();
    PgBinaryResult(PgBinaryResult&&) noexcept;
    PgBinaryResult& operator=(PgBinaryResult&&) noexcept;

    int rows() const;
    bool isNull(int row, int column) const;
    // A bytea column's bytes, without a copy (valid while this result lives).
    std::string_view bytes(int row, int column) const;
    // A smallint, integer or bigint column.
    std::int64_t integer(int row, int column) const;

private:
    friend PgBinaryResult execBinary(Connection&, const std::string&, const QVariantList&, const std::string&);
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Executes `sql` (placeholders `?`, as everywhere in the catalogue) on a PostgreSQL catalogue:
// a QByteArray value is sent as binary bytea, a null QVariant as NULL, anything else as its text.
// The result comes back in binary. Throws the catalogue's errors with `what`.
PgBinaryResult execBinary(Connection& c, const std::string& sql, const QVariantList& values, const std::string& what);

}  // namespace lithoscan::cat::db
