// ArtifactLoader: the loading shared by the inspection and annotation pages: an artifact's
// current mesh (with its newest annotation set's labels) is loaded from the catalogue in a
// worker thread (mesh_arrays.h) with its topology figures; the page is told when.
#pragma once

#include <cstdint>
#include <memory>

#include <QFutureWatcher>
#include <QObject>
#include <QString>

#include "controllers/mesh_arrays.h"
#include "mesh/mesh_stats.h"

namespace lithoscan::ui {

class MeshActor;
class VtkViewport;

class ArtifactLoader : public QObject {
    Q_OBJECT

public:
    explicit ArtifactLoader(QObject* parent = nullptr);
    void load(const QString& location, qint64 artifactId);
    bool loading() const { return watcher_.isRunning(); }
    qint64 artifactId() const { return id_; }

signals:
    // The mesh and its topology figures (holes, components, ...), both computed in the worker.
    void loaded(qint64 artifactId, std::shared_ptr<const MeshArrays> mesh, std::shared_ptr<const MeshStats> stats);
    void failed(const QString& message);

private:
    struct Result {
        std::shared_ptr<const MeshArrays> mesh;
        std::shared_ptr<const MeshStats> stats;
        QString error;
    };
    QFutureWatcher<Result> watcher_;
    qint64 id_ = 0;
};

}  // namespace lithoscan::ui
