// The libpq side of pg_binary.h (https://www.postgresql.org/docs/15/libpq-exec.html: PQexecParams
// with paramFormats 1 for the blobs and resultFormat 1).
#include "catalogue/pg_binary.h"

#include <cstring>
#include <vector>

#include <libpq-fe.h>

#include <QByteArray>
#include <QSqlDriver>

#include "catalogue/catalogue_errors.h"
#include "io/byte_order.h"

namespace lithoscan::cat::db {
namespace {

constexpr Oid kByteaOid = 17, kInt2Oid = 21, kInt4Oid = 23, kInt8Oid = 20;

PGconn* libpqConnection(Connection& c) {
    if (c.engine() != Engine::Postgres) throw DatabaseError("binary statements are for PostgreSQL catalogues only");
    const QVariant handle = c.database().driver()->handle();
    // The type name is libpq's struct: "pg_conn*" with Qt 6.4 (PGconn is its typedef).
    if (!handle.isValid() || (std::strcmp(handle.typeName(), "PGconn*") != 0 && std::strcmp(handle.typeName(), "pg_conn*") != 0))
        throw DatabaseError("Qt's PostgreSQL driver gave no libpq connection for " + c.location().display);
    PGconn* conn = *static_cast<PGconn* const*>(handle.constData());
    if (!conn) throw DatabaseError("the connection to " + c.location().display + " is closed");
    return conn;
}

// `?` placeholders as PostgreSQL's $1, $2, ... (outside quoted text).
std::string numbered(const std::string& sql) {
    std::string out;
    out.reserve(sql.size() + 16);
    int n = 0;
    char quote = 0;
    for (char ch : sql) {
        if (quote) {
            if (ch == quote) quote = 0;
            out += ch;
        } else if (ch == '\'' || ch == '"') {
            quote = ch;
            out += ch;
        } else if (ch == '?') {
            out += '$' + std::to_string(++n);
        } else {
            out += ch;
        }
    }
    return out;
}

}  // namespace

struct PgBinaryResult::Impl {
    PGresult* result = nullptr;
    ~Impl() {
        if (result) PQclear(result);
    }
};

PgBinaryResult::PgBinaryResult() : impl_(std::make_unique<Impl>()) {}
PgBinaryResult::~PgBinaryResult() = default;
PgBinaryResult::PgBinaryResult(PgBinaryResult&&) noexcept = default;
PgBinaryResult& PgBinaryResult::operator=(PgBinaryResult&&) noexcept = default;

int PgBinaryResult::rows() const { return impl_->result ? PQntuples(impl_->result) : 0; }

bool PgBinaryResult::isNull(int row, int column) const { return PQgetisnull(impl_->result, row, column) != 0; }

std::string_view PgBinaryResult::bytes(int row, int column) const {
    return {PQgetvalue(impl_->result, row, column), static_cast<std::size_t>(PQgetlength(impl_->result, row, column))};
}

std::int64_t PgBinaryResult::integer(int row, int column) const {
    const char* p = PQgetvalue(impl_->result, row, column);
    const int length = PQgetlength(impl_->result, row, column);
    const bool swap = io::needsSwap(false);  // binary integers are in network byte order
    switch (PQftype(impl_->result, column)) {
        case kInt8Oid: if (length == 8) return io::loadScalar<std::int64_t>(p, swap); break;
        case kInt4Oid: if (length == 4) return io::loadScalar<std::int32_t>(p, swap); break;
        case kInt2Oid: if (length == 2) return io::loadScalar<std::int16_t>(p, swap); break;
        default: break;
    }
    throw DatabaseError("column " + std::to_string(column) + " of a binary result is not an integer");
}

PgBinaryResult execBinary(Connection& c, const std::string& sql, const QVariantList& values, const std::string& what) {
    PGconn* conn = libpqConnection(c);
    // Qt reads a forward-only result row by row and leaves what was not read on the connection
    // until its next statement, which discards it first (QPSQLDriverPrivate::discardResults).
    // So does this one: libpq refuses a statement while another's results are pending.
    if (PQtransactionStatus(conn) == PQTRANS_ACTIVE) {
        while (PGresult* pending = PQgetResult(conn)) PQclear(pending);
    }

    const std::size_t n = values.size();
    std::vector<QByteArray> text(n);
    std::vector<const char*> pointers(n, nullptr);
    std::vector<int> lengths(n, 0), formats(n, 0);
    std::vector<Oid> types(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
        const QVariant& v = values[static_cast<qsizetype>(i)];
        if (v.isNull()) continue;  // NULL: no pointer
        if (v.metaType().id() == QMetaType::QByteArray) {
            text[i] = v.toByteArray();
            types[i] = kByteaOid;
            formats[i] = 1;
        } else {
            text[i] = v.toString().toUtf8();
        }
        pointers[i] = text[i].constData();
        lengths[i] = static_cast<int>(text[i].size());
    }
    PgBinaryResult out;
    out.impl_->result = PQexecParams(conn, numbered(c.translate(sql)).c_str(), static_cast<int>(n), types.data(), pointers.data(),
                                     lengths.data(), formats.data(), 1);
    const ExecStatusType status = out.impl_->result ? PQresultStatus(out.impl_->result) : PGRES_FATAL_ERROR;
    if (status != PGRES_COMMAND_OK && status != PGRES_TUPLES_OK) {
        const char* code = out.impl_->result ? PQresultErrorField(out.impl_->result, PG_DIAG_SQLSTATE) : nullptr;
        std::string message = out.impl_->result ? PQresultErrorMessage(out.impl_->result) : PQerrorMessage(conn);
        while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
        c.failNative(code ? code : "", message, what);
    }
    return out;
}

}  // namespace lithoscan::cat::db
