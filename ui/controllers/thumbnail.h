// Thumbnails of artifacts for the catalogue's table (issue 15, "Catalogue": rendered offscreen
// once and cached). A mesh is drawn from above with flat shading and its label colours by a
// painter's algorithm into a QImage: no OpenGL context is needed, so thumbnails render in a
// worker thread while the table scrolls. Cached as PNG files named by catalogue, artifact and
// mesh version, so a new mesh version gets a new thumbnail.
#pragma once

#include <QImage>
#include <QSize>
#include <QString>

#include "catalogue/labels.h"
#include "controllers/mesh_arrays.h"

namespace lithoscan::ui {

QImage renderThumbnail(const MeshArrays& mesh, const cat::Legend& legend, QSize size);

// The cache file of an artifact's thumbnail under `cacheFolder`.
QString thumbnailPath(const QString& cacheFolder, const QString& location, qint64 artifactId, int meshVersion);

}  // namespace lithoscan::ui
