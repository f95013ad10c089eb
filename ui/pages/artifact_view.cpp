// Loading an artifact's mesh in a worker (artifact_view.h).
#include "pages/artifact_view.h"

#include <QtConcurrent/QtConcurrentRun>

#include "base/error.h"

namespace lithoscan::ui {

ArtifactLoader::ArtifactLoader(QObject* parent) : QObject(parent) {
    connect(&watcher_, &QFutureWatcher<Result>::finished, this, [this] {
        const Result r = watcher_.result();
        if (r.mesh) emit loaded(id_, r.mesh);
        else emit failed(r.error);
    });
}

void ArtifactLoader::load(const QString& location, qint64 artifactId) {
    if (watcher_.isRunning()) watcher_.waitForFinished();  // one at a time; the last asked wins
    id_ = artifactId;
    watcher_.setFuture(QtConcurrent::run([loc = location.toStdString(), artifactId] {
        Result r;
        try {
            r.mesh = std::make_shared<const MeshArrays>(loadArtifactMesh(loc, artifactId));
        } catch (const Error& e) {
            r.error = QString::fromStdString(e.what());
        }
        return r;
    }));
}

}  // namespace lithoscan::ui
