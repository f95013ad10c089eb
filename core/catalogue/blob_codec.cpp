// The catalogue's blob layouts (blob_codec.h). Little-endian on disk whatever the machine, so
// a catalogue moves between workstations.
#include "catalogue/blob_codec.h"

#include <bit>
#include <cstring>

#include "catalogue/catalogue_errors.h"

namespace lithoscan::cat::blob {
namespace {

static_assert(std::endian::native == std::endian::little || std::endian::native == std::endian::big);

template <class T>
void appendScalars(QByteArray& out, const T* data, std::size_t n) {
    const auto at = out.size();
    out.resize(at + static_cast<qsizetype>(n * sizeof(T)));
    char* dst = out.data() + at;
    std::memcpy(dst, data, n * sizeof(T));
    if constexpr (std::endian::native == std::endian::big && sizeof(T) > 1) {
        for (std::size_t i = 0; i < n; ++i) std::reverse(dst + i * sizeof(T), dst + (i + 1) * sizeof(T));
    }
}

template <class T>
void readScalars(const char*& p, T* out, std::size_t n) {
    std::memcpy(out, p, n * sizeof(T));
    if constexpr (std::endian::native == std::endian::big && sizeof(T) > 1) {
        char* bytes = reinterpret_cast<char*>(out);
        for (std::size_t i = 0; i < n; ++i) std::reverse(bytes + i * sizeof(T), bytes + (i + 1) * sizeof(T));
    }
    p += n * sizeof(T);
}

constexpr std::uint32_t kCloudLayout = 1;
constexpr std::uint32_t kFlagNormals = 1, kFlagHeads = 2;
constexpr std::size_t kCloudHeader = 4 + 4 + 8 + 4;

}  // namespace

QByteArray encodeLabels(const std::vector<std::int32_t>& labels) {
    QByteArray out;
    appendScalars(out, labels.data(), labels.size());
    return out;
}

std::vector<std::int32_t> decodeLabels(const QByteArray& bytes, std::size_t faces, const std::string& what) {
    if (static_cast<std::size_t>(bytes.size()) != faces * sizeof(std::int32_t)) {
        throw CatalogueError(what + " is damaged: " + std::to_string(bytes.size()) + " bytes of labels for " +
                             std::to_string(faces) + " faces (" + std::to_string(faces * 4) + " expected)");
    }
    std::vector<std::int32_t> labels(faces);
    const char* p = bytes.constData();
    readScalars(p, labels.data(), faces);
    return labels;
}

QByteArray encodeCloud(const PointCloud& cloud) {
    QByteArray out;
    const std::uint64_t n = cloud.size();
    const std::uint32_t flags = (cloud.hasNormals() ? kFlagNormals : 0) | (cloud.hasHeads() ? kFlagHeads : 0);
    out.reserve(static_cast<qsizetype>(kCloudHeader + n * (12 + (flags & kFlagNormals ? 12 : 0) + (flags & kFlagHeads ? 1 : 0))));
    out.append("LSPC", 4);
    appendScalars(out, &kCloudLayout, 1);
    appendScalars(out, &n, 1);
    appendScalars(out, &flags, 1);
    appendScalars(out, cloud.xs().data(), n);
    appendScalars(out, cloud.ys().data(), n);
    appendScalars(out, cloud.zs().data(), n);
    if (flags & kFlagNormals) {
        appendScalars(out, cloud.nxs().data(), n);
        appendScalars(out, cloud.nys().data(), n);
        appendScalars(out, cloud.nzs().data(), n);
    }
    if (flags & kFlagHeads) appendScalars(out, reinterpret_cast<const std::uint8_t*>(cloud.heads().data()), n);
    return out;
}

PointCloud decodeCloud(const QByteArray& bytes, const std::string& what) {
    const auto size = static_cast<std::size_t>(bytes.size());
    if (size < kCloudHeader || std::memcmp(bytes.constData(), "LSPC", 4) != 0)
        throw CatalogueError(what + " is damaged: not a stored point cloud");
    const char* p = bytes.constData() + 4;
    std::uint32_t layout = 0, flags = 0;
    std::uint64_t n = 0;
    readScalars(p, &layout, 1);
    readScalars(p, &n, 1);
    readScalars(p, &flags, 1);
    if (layout != kCloudLayout) throw CatalogueError(what + " has cloud layout " + std::to_string(layout) + ", which this Lithoscan does not know");
    const std::uint64_t perPoint = 12 + (flags & kFlagNormals ? 12 : 0) + (flags & kFlagHeads ? 1 : 0);
    if (n > (size - kCloudHeader) / perPoint || kCloudHeader + n * perPoint != size)
        throw CatalogueError(what + " is damaged: " + std::to_string(size) + " bytes cannot hold " + std::to_string(n) + " points");
    PointCloud cloud(static_cast<std::size_t>(n));
    readScalars(p, cloud.xs().data(), n);
    readScalars(p, cloud.ys().data(), n);
    readScalars(p, cloud.zs().data(), n);
    if (flags & kFlagNormals) {
        cloud.enableNormals();
        readScalars(p, cloud.nxs().data(), n);
        readScalars(p, cloud.nys().data(), n);
        readScalars(p, cloud.nzs().data(), n);
    }
    if (flags & kFlagHeads) {
        cloud.enableHeads();
        readScalars(p, reinterpret_cast<std::uint8_t*>(cloud.heads().data()), n);
    }
    return cloud;
}

}  // namespace lithoscan::cat::blob
