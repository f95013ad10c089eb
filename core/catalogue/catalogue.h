// The artifact catalogue (issue 14; seed paper section I: the lab's archive of scanned stone
// tools): artifacts with their metadata, scan sessions and provenance, OpenMesh meshes in OM
// format with earlier versions kept, per-face annotation sets with versions, and a change
// history, on Qt SQL with one code path for two engines: a single-file SQLite catalogue
// (".lithocat", WAL, foreign keys on) for one workstation and PostgreSQL for a lab.
//
// Guarantees: every public call that writes is one transaction (a process killed during it
// leaves the catalogue as before or with the write complete); a writer waits for another one
// up to `busyTimeoutMs` and then gets Busy; edits carry the row version they were based on and a stale
// one is refused (Conflict) on both engines. A Catalogue is one connection: use it from one
// thread at a time (the GUI opens one per worker thread).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "catalogue/catalogue_errors.h"
#include "catalogue/records.h"
#include "geometry/point_cloud.h"
#include "mesh/indexed_mesh.h"
#include "mesh/tri_mesh.h"

namespace lithoscan::cat {

struct OpenOptions {
    bool readOnly = false;      // refuse every write with a clear message
    int busyTimeoutMs = 10000;  // how long a writer waits for another (SQLite's busy handler, PostgreSQL's lock_timeout)
    std::string user;           // who the history names; "" = the login name
};

class Catalogue {
public:
    // The schema this Lithoscan writes; older catalogues are upgraded in place on open.
    static int currentSchemaVersion() noexcept;

    // `location`: a file path (".lithocat"), or "postgresql://USER[:PASSWORD]@HOST[:PORT]/DB"
    // (a `?host=FOLDER` parameter names a unix-socket folder). create() refuses an existing
    // catalogue; open() refuses a missing one, a file that is not a catalogue and a catalogue of
    // a newer schema (SchemaError), and upgrades an older one.
    static Catalogue create(const std::string& location, const OpenOptions& options = {});
    static Catalogue open(const std::string& location, const OpenOptions& options = {});
    // True for a PostgreSQL URL.
    static bool isServerLocation(const std::string& location);

    Catalogue(Catalogue&&) noexcept;
    Catalogue& operator=(Catalogue&&) noexcept;
    ~Catalogue();

    CatalogueInfo info();
    const std::string& user() const noexcept;

    // --- artifacts ---
    // Conflict for an inventory number that exists in the collection; InvalidArgument for an
    // empty one.
    std::int64_t addArtifact(const ArtifactMetadata& meta);
    // NotFound for an unknown number; `collection` "" matches any collection, and a number that
    // several collections use then asks for one (InvalidArgument).
    ArtifactRow artifact(const std::string& inventory, const std::string& collection = {});
    ArtifactRow artifactById(std::int64_t id);
    std::optional<std::int64_t> findArtifact(const std::string& inventory, const std::string& collection = {});
    // Filters combine with AND; rows come ordered by collection and inventory number.
    std::vector<ArtifactRow> list(const std::vector<Filter>& filters = {});
    // Sets fields by name (records.h: standard or free; an empty value removes a free field).
    // `basedOnRowVersion`: the row version the edit was made on (0: the current one); a stale
    // one throws Conflict naming who changed the artifact and when. Returns the new row version.
    std::int64_t editArtifact(std::int64_t id, const std::vector<std::pair<std::string, std::string>>& changes,
                              std::int64_t basedOnRowVersion = 0);

    // --- meshes ---
    // Stores a new version and makes it current; earlier versions are kept.
    MeshInfo storeMesh(std::int64_t artifactId, const TriMesh& mesh, const std::string& source);
    std::vector<MeshInfo> meshVersions(std::int64_t artifactId);
    // The current version, or `version`. NotFound when there is none; CatalogueError naming the
    // artifact and version when the stored OM data is damaged.
    TriMesh loadMesh(std::int64_t artifactId, std::optional<int> version = std::nullopt);
    void setCurrentMesh(std::int64_t artifactId, int version);

    // --- the merged point cloud and the provenance, kept with the current mesh version ---
    CloudInfo storeCloud(std::int64_t artifactId, const PointCloud& cloud);
    std::optional<CloudInfo> cloudInfo(std::int64_t artifactId, std::optional<int> meshVersion = std::nullopt);
    // NotFound when the mesh version has no cloud.
    PointCloud loadCloud(std::int64_t artifactId, std::optional<int> meshVersion = std::nullopt);
    void storeProvenance(std::int64_t artifactId, const Provenance& provenance);
    std::optional<Provenance> provenance(std::int64_t artifactId, std::optional<int> meshVersion = std::nullopt);

    // --- annotations ---
    // A new version of the set on the artifact's current mesh (or `meshVersion`). InvalidArgument
    // when the label count is not the mesh's face count. `basedOnVersion`: the set version the
    // user edited (0: none or the newest); a newer one saved meanwhile throws Conflict.
    AnnotationVersionInfo saveAnnotations(std::int64_t artifactId, const AnnotationSet& set, const std::string& note = {},
                                          int basedOnVersion = 0, std::optional<int> meshVersion = std::nullopt);
    std::vector<std::string> annotationSets(std::int64_t artifactId);
    std::vector<AnnotationVersionInfo> annotationVersions(std::int64_t artifactId, const std::string& set);
    // The newest version, or `version`; NotFound for an unknown set or version.
    AnnotationSet loadAnnotations(std::int64_t artifactId, const std::string& set, std::optional<int> version = std::nullopt);
    AnnotationDiff compareAnnotations(std::int64_t artifactId, const std::string& set, int versionA, int versionB);
    // Saves `version`'s labels again as the newest version.
    AnnotationVersionInfo restoreAnnotations(std::int64_t artifactId, const std::string& set, int version);

    // --- history and checks ---
    std::vector<HistoryEntry> history(std::int64_t artifactId);
    CheckReport check();

    // Runs `work` as one transaction: everything it writes lands together or not at all.
    void transaction(const std::function<void()>& work);

    struct Impl;

private:
    explicit Catalogue(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace lithoscan::cat
