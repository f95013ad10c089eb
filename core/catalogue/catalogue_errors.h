// The catalogue's failures (issue 14). Each names what is wrong in words a curator can act on;
// a failed call has changed nothing (every write is one transaction).
#pragma once

#include "base/error.h"

namespace lithoscan::cat {

class CatalogueError : public Error {
public:
    using Error::Error;
};

// The catalogue cannot be reached or used: no such file, not a catalogue, the server is down,
// the password is wrong, the file is read-only, the disk is full.
class DatabaseError : public CatalogueError {
public:
    using CatalogueError::CatalogueError;
};

// A catalogue written by a newer Lithoscan, or one whose schema is damaged.
class SchemaError : public CatalogueError {
public:
    using CatalogueError::CatalogueError;
};

// An unknown inventory number, mesh version or annotation set.
class NotFound : public CatalogueError {
public:
    using CatalogueError::CatalogueError;
};

// A duplicate inventory number, or an edit based on a row another user changed since
// (a stale row version): nothing was overwritten.
class Conflict : public CatalogueError {
public:
    using CatalogueError::CatalogueError;
};

// Another program holds the catalogue's write lock for longer than the busy timeout.
class Busy : public DatabaseError {
public:
    using DatabaseError::DatabaseError;
};

}  // namespace lithoscan::cat
