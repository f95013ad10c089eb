// Offscreen thumbnails (thumbnail.h).
#include "controllers/thumbnail.h"

#include <QCryptographicHash>
#include <QDir>
#include <QPainter>
#include <QPolygonF>

#include <algorithm>
#include <numeric>

#include <Eigen/Geometry>

namespace lithoscan::ui {

QImage renderThumbnail(const MeshArrays& m, const cat::Legend& legend, QSize size) {
    QImage image(size, QImage::Format_ARGB32_Premultiplied);
    image.fill(Qt::transparent);
    if (m.faceCount() == 0) return image;
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = Eigen::Vector3f::Constant(-1e30f);
    for (std::size_t i = 0; i < m.vertexCount(); ++i) {
        const Eigen::Vector3f p = Eigen::Vector3f::Map(&m.xyz[3 * i]);
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    const float extent = std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1e-6f});
    const float scale = 0.92f * static_cast<float>(std::min(size.width(), size.height())) / extent;
    const float cx = 0.5f * (lo.x() + hi.x()), cy = 0.5f * (lo.y() + hi.y());
    // Faces from the lowest to the highest (seen from above), so nearer ones paint over.
    std::vector<std::uint32_t> order(m.faceCount());
    std::iota(order.begin(), order.end(), 0u);
    auto vertex = [&](std::uint32_t f, int k) { return Eigen::Vector3f::Map(&m.xyz[3 * std::size_t{m.triangles[3 * std::size_t{f} + static_cast<std::size_t>(k)]}]); };
    std::vector<float> depth(m.faceCount());
    for (std::uint32_t f = 0; f < m.faceCount(); ++f) depth[f] = vertex(f, 0).z() + vertex(f, 1).z() + vertex(f, 2).z();
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return depth[a] < depth[b]; });
    const Eigen::Vector3f light = Eigen::Vector3f(-0.4f, 0.5f, 1.0f).normalized();
    QPainter p(&image);
    p.setRenderHint(QPainter::Antialiasing, false);
    p.setPen(Qt::NoPen);
    const float w = static_cast<float>(size.width()), h = static_cast<float>(size.height());
    for (std::uint32_t f : order) {
        const Eigen::Vector3f a = vertex(f, 0), b = vertex(f, 1), c = vertex(f, 2);
        const Eigen::Vector3f n = (b - a).cross(c - a);
        if (n.z() <= 0) continue;  // facing away from the camera above
        const float shade = 0.35f + 0.65f * std::max(0.0f, n.normalized().dot(light));
        const std::uint32_t rgb = cat::labelColour(legend, m.labels.empty() ? 0 : m.labels[f]);
        const QColor colour(static_cast<int>(static_cast<float>((rgb >> 16) & 0xff) * shade),
                            static_cast<int>(static_cast<float>((rgb >> 8) & 0xff) * shade),
                            static_cast<int>(static_cast<float>(rgb & 0xff) * shade));
        p.setBrush(colour);
        const QPointF pts[3] = {{w / 2 + (a.x() - cx) * scale, h / 2 - (a.y() - cy) * scale},
                                {w / 2 + (b.x() - cx) * scale, h / 2 - (b.y() - cy) * scale},
                                {w / 2 + (c.x() - cx) * scale, h / 2 - (c.y() - cy) * scale}};
        p.drawPolygon(pts, 3);
    }
    return image;
}

QString thumbnailPath(const QString& cacheFolder, const QString& location, qint64 artifactId, int meshVersion) {
    const QString key = QString::fromLatin1(QCryptographicHash::hash(location.toUtf8(), QCryptographicHash::Sha1).toHex().left(16));
    return QDir(cacheFolder).filePath(QStringLiteral("%1/%2-v%3.png").arg(key).arg(artifactId).arg(meshVersion));
}

}  // namespace lithoscan::ui
