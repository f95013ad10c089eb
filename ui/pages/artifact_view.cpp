// Loading an artifact's mesh in a worker (artifact_view.h).
#include "pages/artifact_view.h"

#include <QtConcurrent/QtConcurrentRun>

#include "base/error.h"
#include "base/thread_priority.h"

namespace lithoscan::ui {

ArtifactLoader::ArtifactLoader(QObject* parent) : QObject(parent) {
    connect(&watcher_, &QFutureWatcher<Result>::finished, this, [this] {
        const Result r = watcher_.result();
        if (r.mesh) emit loaded(id_, r.mesh, r.stats);
        else emit failed(r.error);
    });
}

void ArtifactLoader::load(const QString& location, qint64 artifactId) {
    if (watcher_.isRunning()) watcher_.waitForFinished();  // one at a time; the last asked wins
    id_ = artifactId;
    watcher_.setFuture(QtConcurrent::run([loc = location.toStdString(), artifactId] {
        runThisThreadInBackground();
        Result r;
        try {
            auto mesh = std::make_shared<const MeshArrays>(loadArtifactMesh(loc, artifactId));
            IndexedMesh m;
            m.vertices.reserve(mesh->vertexCount());
            for (std::size_t i = 0; i < mesh->vertexCount(); ++i)
                m.vertices.addPoint({mesh->xyz[3 * i], mesh->xyz[3 * i + 1], mesh->xyz[3 * i + 2]});
            m.triangles.resize(mesh->faceCount());
            for (std::size_t f = 0; f < mesh->faceCount(); ++f)
                m.triangles[f] = {mesh->triangles[3 * f], mesh->triangles[3 * f + 1], mesh->triangles[3 * f + 2]};
            r.stats = std::make_shared<const MeshStats>(computeMeshStats(m));
            r.mesh = std::move(mesh);
        } catch (const Error& e) {
            r.error = QString::fromStdString(e.what());
        }
        return r;
    }));
}

}  // namespace lithoscan::ui
