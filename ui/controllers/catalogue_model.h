// CatalogueModel: the catalogue page's table (issue 15, "Catalogue"; issue 14's catalogue). A row
// per artifact with its thumbnail, inventory number and metadata; metadata cells are editable
// and saved at once as one edit (with the row version, so a colleague's newer edit is not
// overwritten: the conflict is reported). Field filters go to the catalogue's query (filters
// on any field, "contains" with ~); the free-text search is the page's proxy model.
// Thumbnails render in a worker thread (thumbnail.h) and are cached on disk; a new mesh version
// (seen at refresh()) gets a new one.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <vector>

#include <QAbstractTableModel>
#include <QHash>
#include <QImage>
#include <QString>
#include <QThreadPool>

#include "catalogue/catalogue.h"

namespace lithoscan::ui {

class CatalogueModel : public QAbstractTableModel {
    Q_OBJECT

public:
    enum Column { Thumbnail, Inventory, Collection, Site, Context, Material, Class, Faces, Modified, ColumnCount };
    static constexpr int ArtifactIdRole = Qt::UserRole + 1;

    explicit CatalogueModel(QObject* parent = nullptr);
    ~CatalogueModel() override;

    // Opens (or creates) a catalogue; false and error() on failure (the old one stays open).
    bool open(const QString& location, bool create = false);
    bool isOpen() const noexcept { return catalogue_.has_value(); }
    QString location() const { return location_; }
    QString error() const { return error_; }
    cat::Catalogue* catalogue() { return catalogue_ ? &*catalogue_ : nullptr; }

    // "field=value" or "field~part", as the CLI's --filter; false for a malformed one.
    bool setFilters(const QStringList& filters);
    void refresh();  // lists again (after processing stored new artifacts)

    void setThumbnailCache(const QString& folder) { cacheFolder_ = folder; }
    QImage thumbnail(qint64 artifactId) const { return thumbnails_.value(artifactId); }

    int rowCount(const QModelIndex& parent = {}) const override;
    int columnCount(const QModelIndex& parent = {}) const override;
    QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
    QVariant headerData(int section, Qt::Orientation orientation, int role = Qt::DisplayRole) const override;
    Qt::ItemFlags flags(const QModelIndex& index) const override;
    bool setData(const QModelIndex& index, const QVariant& value, int role = Qt::EditRole) override;

    const cat::ArtifactRow& artifact(int row) const { return rows_.at(static_cast<std::size_t>(row)); }
    int rowOf(qint64 artifactId) const;
    // Saves a field of an artifact (standard or free); false, error() and problem() on a
    // conflict (a newer edit saved meanwhile: it is kept, and the row then shows it).
    bool editField(int row, const std::string& field, const std::string& value);

signals:
    void opened(const QString& location);
    void problem(const QString& message);
    void thumbnailReady(qint64 artifactId);

private:
    static std::string fieldOf(int column);
    void requestThumbnail(const cat::ArtifactRow& row) const;

    std::optional<cat::Catalogue> catalogue_;
    QString location_, error_, cacheFolder_;
    std::vector<cat::Filter> filters_;
    std::vector<cat::ArtifactRow> rows_;
    QHash<qint64, QImage> thumbnails_;
    mutable std::map<qint64, int> requested_;  // artifact -> the mesh version its thumbnail shows
    mutable QThreadPool pool_;
};

}  // namespace lithoscan::ui
