// The catalogue page's table (catalogue_model.h).
#include "controllers/catalogue_model.h"

#include <QDir>
#include <QFileInfo>
#include <QPointer>
#include <QRegularExpression>
#include <QRunnable>

#include "base/error.h"
#include "base/thread_priority.h"
#include "controllers/mesh_arrays.h"
#include "controllers/thumbnail.h"

namespace lithoscan::ui {

namespace {
constexpr int kThumbnailSize = 64;
}

CatalogueModel::CatalogueModel(QObject* parent) : QAbstractTableModel(parent) { pool_.setMaxThreadCount(1); }

CatalogueModel::~CatalogueModel() {
    pool_.clear();
    pool_.waitForDone();
}

bool CatalogueModel::open(const QString& location, bool create) {
    try {
        const std::string loc = location.toStdString();
        cat::Catalogue c = create ? cat::Catalogue::create(loc) : cat::Catalogue::open(loc);
        beginResetModel();
        catalogue_.reset();
        catalogue_.emplace(std::move(c));
        location_ = location;
        filters_.clear();
        rows_ = catalogue_->list();
        thumbnails_.clear();
        requested_.clear();
        endResetModel();
        emit opened(location);
        return true;
    } catch (const Error& e) {
        error_ = QString::fromStdString(e.what());
        return false;
    }
}

bool CatalogueModel::setFilters(const QStringList& filters) {
    std::vector<cat::Filter> parsed;
    for (const QString& f : filters) {
        if (f.trimmed().isEmpty()) continue;
        const qsizetype at = f.indexOf(QRegularExpression(QStringLiteral("[=~]")));
        if (at <= 0) {
            error_ = tr("A filter reads field=value or field~part, e.g. material=flint; \"%1\" does not.").arg(f);
            return false;
        }
        parsed.push_back({f.left(at).trimmed().toStdString(), f.mid(at + 1).trimmed().toStdString(), f[at] == QLatin1Char('~')});
    }
    filters_ = std::move(parsed);
    refresh();
    return true;
}

void CatalogueModel::refresh() {
    if (!catalogue_) return;
    try {
        auto rows = catalogue_->list(filters_);
        beginResetModel();
        rows_ = std::move(rows);
        // A thumbnail of an older mesh version goes; the view asks for the new one.
        for (const cat::ArtifactRow& r : rows_) {
            const auto asked = requested_.find(r.id);
            if (asked == requested_.end() || (r.currentMesh && asked->second == r.currentMesh->version)) continue;
            requested_.erase(asked);
            thumbnails_.remove(r.id);
        }
        endResetModel();
    } catch (const Error& e) {
        error_ = QString::fromStdString(e.what());
        emit problem(error_);
    }
}

int CatalogueModel::rowCount(const QModelIndex& parent) const { return parent.isValid() ? 0 : static_cast<int>(rows_.size()); }
int CatalogueModel::columnCount(const QModelIndex& parent) const { return parent.isValid() ? 0 : ColumnCount; }

std::string CatalogueModel::fieldOf(int column) {
    switch (column) {
        case Inventory: return "inventory";
        case Collection: return "collection";
        case Site: return "site";
        case Context: return "context";
        case Material: return "material";
        case Class: return "class";
        default: return {};
    }
}

int CatalogueModel::rowOf(qint64 artifactId) const {
    for (std::size_t k = 0; k < rows_.size(); ++k)
        if (rows_[k].id == artifactId) return static_cast<int>(k);
    return -1;
}

void CatalogueModel::requestThumbnail(const cat::ArtifactRow& row) const {
    if (!row.currentMesh) return;
    const int version = row.currentMesh->version;
    const auto asked = requested_.find(row.id);
    if (asked != requested_.end() && asked->second == version) return;
    requested_[row.id] = version;
    const QString cache = cacheFolder_.isEmpty() ? QString() : thumbnailPath(cacheFolder_, location_, row.id, version);
    QPointer<CatalogueModel> self(const_cast<CatalogueModel*>(this));
    pool_.start([self, cache, location = location_.toStdString(), id = row.id, version] {
        runThisThreadInBackground();
        QImage image;
        if (!cache.isEmpty() && QFileInfo::exists(cache)) image.load(cache);
        if (image.isNull()) {
            try {
                const MeshArrays mesh = loadArtifactMesh(location, id);
                image = renderThumbnail(mesh, cat::defaultLegend(mesh.labels), QSize(kThumbnailSize, kThumbnailSize));
                if (!cache.isEmpty() && QDir().mkpath(QFileInfo(cache).path())) image.save(cache);
            } catch (const Error&) {
                return;  // no thumbnail; the row says what it can
            }
        }
        QMetaObject::invokeMethod(
            self, [self, id, version, image] {
                if (!self) return;
                const auto wanted = self->requested_.find(id);
                if (wanted == self->requested_.end() || wanted->second != version) return;  // an older mesh's
                self->thumbnails_.insert(id, image);
                const int r = self->rowOf(id);
                if (r >= 0) emit self->dataChanged(self->index(r, Thumbnail), self->index(r, Thumbnail));
                emit self->thumbnailReady(id);
            },
            Qt::QueuedConnection);
    });
}

QVariant CatalogueModel::data(const QModelIndex& index, int role) const {
    if (!index.isValid() || index.row() >= rowCount()) return {};
    const cat::ArtifactRow& r = rows_[static_cast<std::size_t>(index.row())];
    if (role == ArtifactIdRole) return static_cast<qlonglong>(r.id);
    if (index.column() == Thumbnail) {
        if (role == Qt::DecorationRole) {
            const auto it = thumbnails_.find(r.id);
            if (it != thumbnails_.end()) return *it;
            requestThumbnail(r);
            return {};
        }
        if (role == Qt::SizeHintRole) return QSize(kThumbnailSize + 4, kThumbnailSize + 4);
        return {};
    }
    if (role != Qt::DisplayRole && role != Qt::EditRole) return {};
    switch (index.column()) {
        case Faces: return r.currentMesh ? QVariant(static_cast<qulonglong>(r.currentMesh->faces)) : QVariant();
        case Modified: return QString::fromStdString(r.modified);
        default: return QString::fromStdString(cat::fieldValue(r.meta, fieldOf(index.column())));
    }
}

QVariant CatalogueModel::headerData(int section, Qt::Orientation orientation, int role) const {
    if (orientation != Qt::Horizontal || role != Qt::DisplayRole) return QAbstractTableModel::headerData(section, orientation, role);
    switch (section) {
        case Thumbnail: return tr("View");
        case Inventory: return tr("Inventory number");
        case Collection: return tr("Collection");
        case Site: return tr("Site");
        case Context: return tr("Context / layer");
        case Material: return tr("Material");
        case Class: return tr("Class / type");
        case Faces: return tr("Triangles");
        case Modified: return tr("Modified");
    }
    return {};
}

Qt::ItemFlags CatalogueModel::flags(const QModelIndex& index) const {
    Qt::ItemFlags f = QAbstractTableModel::flags(index);
    if (!fieldOf(index.column()).empty()) f |= Qt::ItemIsEditable;
    return f;
}

bool CatalogueModel::setData(const QModelIndex& index, const QVariant& value, int role) {
    if (role != Qt::EditRole || fieldOf(index.column()).empty()) return false;
    return editField(index.row(), fieldOf(index.column()), value.toString().toStdString());
}

bool CatalogueModel::editField(int row, const std::string& field, const std::string& value) {
    if (!catalogue_ || row < 0 || row >= rowCount()) return false;
    cat::ArtifactRow& r = rows_[static_cast<std::size_t>(row)];
    try {
        catalogue_->editArtifact(r.id, {{field, value}}, r.rowVersion);
        r = catalogue_->artifactById(r.id);
        emit dataChanged(index(row, 0), index(row, ColumnCount - 1));
        return true;
    } catch (const cat::Conflict& e) {
        // A colleague saved the artifact meanwhile: nothing was overwritten. The row shows
        // their version from now on, so that an edit made again is made on it.
        error_ = tr("%1. The row now shows the newer version: make the edit again if it still applies.")
                     .arg(QString::fromStdString(e.what()));
        try {
            r = catalogue_->artifactById(r.id);
            emit dataChanged(index(row, 0), index(row, ColumnCount - 1));
        } catch (const Error& again) {
            error_ += QLatin1Char(' ') + QString::fromStdString(again.what());
        }
        emit problem(error_);
        return false;
    } catch (const Error& e) {
        error_ = QString::fromStdString(e.what());
        emit problem(error_);
        return false;
    }
}

}  // namespace lithoscan::ui
