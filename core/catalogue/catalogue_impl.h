// What a Catalogue holds (internal to core/catalogue): its connection, who it writes as, and
// the helpers its .cpp files share (the history, row reading, a write transaction).
#pragma once

#include <functional>
#include <string>

#include <QSqlQuery>

#include "catalogue/catalogue.h"
#include "catalogue/database.h"

namespace lithoscan::cat {

struct Catalogue::Impl {
    db::Connection c;
    std::string user;

    Impl(const db::Location& where, const OpenOptions& options, bool mustExist);

    // Runs `work` in a write transaction named `what` (for messages).
    void write(const std::string& what, const std::function<void()>& work);
    void recordHistory(std::int64_t artifactId, const std::string& action, const std::string& field = {},
                       const std::string& oldValue = {}, const std::string& newValue = {});
    // "2026-LS-0001" (or "artifact 17" when it has no number), for messages.
    std::string describe(std::int64_t artifactId);
    void requireArtifact(std::int64_t artifactId);
    // The mesh row of an artifact's version (current when empty): id, version; NotFound.
    std::pair<std::int64_t, int> meshRow(std::int64_t artifactId, std::optional<int> version);
};

// The version this Lithoscan reports in catalogue_info and provenance.
const char* lithoscanVersion() noexcept;

}  // namespace lithoscan::cat
