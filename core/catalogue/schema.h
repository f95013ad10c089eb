// The catalogue's versioned schema (internal to core/catalogue; docs/catalogue.md draws it).
// A catalogue records its schema version in catalogue_info; migration N takes a catalogue from
// version N-1 to N inside one transaction, so an upgrade is complete or not done at all.
#pragma once

#include <string>

#include "catalogue/database.h"

namespace lithoscan::cat::schema {

int currentVersion() noexcept;

// Makes the tables of the current version in an empty database (SchemaError if it holds a
// catalogue already).
void create(db::Connection& c, const std::string& lithoscanVersion);
// The same at an earlier version, as that Lithoscan wrote it: for the migration tests.
void createAtVersion(db::Connection& c, int version, const std::string& lithoscanVersion);

// Checks that the database is a catalogue (SchemaError: "not a Lithoscan catalogue", or "made by
// a newer Lithoscan") and upgrades an older one in place. Returns the version it found.
int verifyAndUpgrade(db::Connection& c);

// The version recorded in the catalogue; 0 when the database holds no catalogue.
int recordedVersion(db::Connection& c);

}  // namespace lithoscan::cat::schema
