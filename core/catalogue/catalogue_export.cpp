// Export from the catalogue and its JSON (catalogue_transfer.h). JSON is written with Qt's
// QJsonDocument; the provenance's stored JSON texts are embedded as objects, not strings.
#include <algorithm>
#include <map>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include "catalogue/catalogue_transfer.h"
#include "catalogue/json_text.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"

namespace lithoscan::cat {
namespace {

QString q(const std::string& s) { return QString::fromStdString(s); }

std::string dump(const QJsonDocument& doc) { return doc.toJson(QJsonDocument::Indented).toStdString(); }

// A stored JSON text as a value: an object or array when it parses, else the text itself.
QJsonValue embedded(const std::string& text) {
    if (text.empty()) return QJsonValue();
    const QJsonDocument d = QJsonDocument::fromJson(QByteArray::fromStdString(text));
    if (d.isObject()) return d.object();
    if (d.isArray()) return d.array();
    return q(text);
}

QJsonObject metadataObject(const ArtifactMetadata& m) {
    QJsonObject o;
    for (const std::string& name : standardFieldNames()) o.insert(q(name), q(fieldValue(m, name)));
    QJsonObject free;
    for (const auto& [k, v] : m.fields) free.insert(q(k), q(v));
    o.insert("fields", free);
    return o;
}

QJsonObject boundsObject(const Bounds& b) {
    return QJsonObject{{"min", QJsonArray{b.min[0], b.min[1], b.min[2]}}, {"max", QJsonArray{b.max[0], b.max[1], b.max[2]}}};
}

QJsonObject meshObject(const MeshInfo& m) {
    QJsonObject o{{"version", m.version},
                  {"current", m.current},
                  {"vertices", static_cast<qint64>(m.vertices)},
                  {"faces", static_cast<qint64>(m.faces)},
                  {"bounds_mm", boundsObject(m.bounds)},
                  {"area_mm2", m.area},
                  {"source", q(m.source)},
                  {"created", q(m.created)},
                  {"author", q(m.author)}};
    o.insert("volume_mm3", m.volume ? QJsonValue(*m.volume) : QJsonValue());
    return o;
}

QJsonObject rowObject(const ArtifactRow& r) {
    QJsonObject o = metadataObject(r.meta);
    o.insert("id", static_cast<qint64>(r.id));
    o.insert("row_version", static_cast<qint64>(r.rowVersion));
    o.insert("created", q(r.created));
    o.insert("modified", q(r.modified));
    o.insert("mesh", r.currentMesh ? QJsonValue(meshObject(*r.currentMesh)) : QJsonValue());
    return o;
}

QJsonObject labelObject(const LabelFigures& f) {
    return QJsonObject{{"label", f.label.value},
                       {"class", q(std::string(labelClassKey(f.label.cls)))},
                       {"scar_number", f.label.scarNumber},
                       {"removal_order", f.label.removalOrder},
                       {"colour", QStringLiteral("#%1").arg(f.label.colour, 6, 16, QLatin1Char('0'))},
                       {"name", q(f.label.name)},
                       {"faces", static_cast<qint64>(f.faces)},
                       {"area_mm2", f.area}};
}

// The mesh with the labels to export: the set's, else the mesh's own property.
struct LabelledMesh {
    IndexedMesh mesh;
    Legend legend;
};

LabelledMesh labelledMesh(Catalogue& catalogue, std::int64_t artifactId, const ExportOptions& options) {
    LabelledMesh out;
    const TriMesh tri = catalogue.loadMesh(artifactId, options.meshVersion);
    out.mesh = toIndexedMesh(tri);
    const auto sets = catalogue.annotationSets(artifactId);
    if (std::find(sets.begin(), sets.end(), options.annotationSet) != sets.end()) {
        const auto versions = catalogue.annotationVersions(artifactId, options.annotationSet);
        const int meshVersion = options.meshVersion ? *options.meshVersion : catalogue.artifactById(artifactId).currentMesh->version;
        // The newest version of the set on this mesh version (or the one asked for).
        std::optional<int> chosen = options.annotationVersion;
        if (!chosen)
            for (const auto& v : versions)
                if (v.meshVersion == meshVersion) chosen = v.version;
        if (chosen) {
            AnnotationSet set = catalogue.loadAnnotations(artifactId, options.annotationSet, *chosen);
            if (set.faceLabels.size() != out.mesh.triangles.size())
                throw InvalidArgument("annotation set " + options.annotationSet + " version " + std::to_string(*chosen) +
                                      " labels another mesh version: choose that mesh version to export it");
            out.mesh.faceLabels = std::move(set.faceLabels);
            out.legend = std::move(set.legend);
        }
    } else if (options.annotationVersion) {
        throw NotFound("no annotation set " + options.annotationSet + " to export");
    }
    if (out.legend.empty() && out.mesh.hasFaceLabels()) out.legend = defaultLegend(out.mesh.faceLabels);
    return out;
}

void writeText(const std::filesystem::path& path, const std::string& text) {
    io::AtomicFileWriter f(path);
    f.write(text);
    f.commit();
}

std::vector<std::vector<std::string>> labelRows(const std::string& inventory, const std::vector<LabelFigures>& figures) {
    std::vector<std::vector<std::string>> rows;
    for (const auto& f : figures) {
        char colour[8];
        std::snprintf(colour, sizeof colour, "#%06x", f.label.colour & 0xffffffu);
        char area[32];
        std::snprintf(area, sizeof area, "%.3f", f.area);
        rows.push_back({inventory, std::to_string(f.label.value), std::string(labelClassKey(f.label.cls)),
                        std::to_string(f.label.scarNumber), std::to_string(f.label.removalOrder), colour, f.label.name,
                        std::to_string(f.faces), area});
    }
    return rows;
}

const std::vector<std::string> kLabelHeader{"inventory", "label", "class", "scar_number", "removal_order", "colour", "name", "faces", "area_mm2"};

}  // namespace

std::string jsonQuoted(const std::string& text) {
    const QByteArray a = QJsonDocument(QJsonArray{q(text)}).toJson(QJsonDocument::Compact);
    return a.mid(1, a.size() - 2).toStdString();
}

std::string jsonObjectOfStrings(const std::vector<std::pair<std::string, std::string>>& fields) {
    QJsonObject o;
    for (const auto& [k, v] : fields) o.insert(q(k), q(v));
    return QJsonDocument(o).toJson(QJsonDocument::Compact).toStdString();
}

std::string safeFileName(const std::string& inventory) {
    std::string out;
    for (unsigned char ch : inventory) out += (std::isalnum(ch) || ch == '-' || ch == '.' || ch >= 0x80) ? static_cast<char>(ch) : '_';
    if (out.empty() || out == "." || out == "..") out = "_" + out;
    return out;
}

MetadataFields exportMetadata(const ArtifactRow& row) {
    MetadataFields f;
    for (const std::string& name : standardFieldNames()) {
        const std::string v = fieldValue(row.meta, name);
        if (!v.empty() || name == "inventory") f.emplace_back(name, v);
    }
    for (const auto& [k, v] : row.meta.fields) {
        std::string key;
        for (unsigned char ch : k) key += (ch <= ' ' || ch == ':' || ch == 0x7f) ? '_' : static_cast<char>(ch);
        f.emplace_back(key.empty() ? "_" : key, v);
    }
    return f;
}

std::vector<LabelFigures> labelFigures(const IndexedMesh& mesh, const Legend& legend) {
    std::map<std::int32_t, LabelFigures> byLabel;
    const PointCloud& v = mesh.vertices;
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
        const std::int32_t label = mesh.hasFaceLabels() ? mesh.faceLabels[f] : kLabelNone;
        auto& fig = byLabel[label];
        const auto& t = mesh.triangles[f];
        const Eigen::Vector3d a = v.position(t[0]).cast<double>(), b = v.position(t[1]).cast<double>(), c = v.position(t[2]).cast<double>();
        fig.area += 0.5 * (b - a).cross(c - a).norm();
        ++fig.faces;
    }
    std::vector<LabelFigures> out;
    for (auto& [label, fig] : byLabel) {
        fig.label = describedLabel(legend, label);
        out.push_back(fig);
    }
    return out;
}

std::vector<std::filesystem::path> exportArtifact(Catalogue& catalogue, std::int64_t artifactId, const std::filesystem::path& path,
                                                  const ExportOptions& options) {
    const ArtifactRow row = catalogue.artifactById(artifactId);
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    if (ext == ".json") {
        writeText(path, artifactJson(catalogue, row));
        return {path};
    }
    if (!row.currentMesh) throw NotFound(row.meta.inventory + " has no mesh to export (export its metadata as .json or .csv)");
    if (ext == ".om") {
        writeTriMesh(path, catalogue.loadMesh(artifactId, options.meshVersion));
        return {path};
    }
    const LabelledMesh lm = labelledMesh(catalogue, artifactId, options);
    if (ext == ".csv") {
        writeText(path, formatCsv(kLabelHeader, labelRows(row.meta.inventory, labelFigures(lm.mesh, lm.legend))));
        return {path};
    }
    const auto format = exportFormatFromPath(path);
    if (!format) throw IoError(path, "unknown export format '" + ext + "' (ply, obj, stl, off, glb, om, json or csv)");
    exportLabelledMesh(path, lm.mesh, lm.legend, exportMetadata(row));
    std::vector<std::filesystem::path> files{path};
    if (*format == ExportFormat::Obj) files.push_back(std::filesystem::path(path).replace_extension(".mtl"));
    return files;
}

FolderExportReport exportArtifacts(Catalogue& catalogue, const std::vector<ArtifactRow>& rows, const std::filesystem::path& folder,
                                   const std::string& meshFormat, const ExportOptions& options) {
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    if (ec) throw IoError(folder, "cannot create the export folder: " + ec.message());
    const std::string ext = meshFormat.empty() || meshFormat[0] == '.' ? meshFormat : "." + meshFormat;
    if (!exportFormatFromPath("x" + ext) && ext != ".om") throw InvalidArgument("unknown mesh format '" + meshFormat + "' for the export");
    FolderExportReport report;
    std::vector<std::string> header{"inventory", "collection", "mesh_file", "record_file", "vertices", "faces", "area_mm2", "volume_mm3"};
    for (const std::string& name : standardFieldNames())
        if (name != "inventory" && name != "collection") header.push_back(name);
    std::vector<std::vector<std::string>> indexRows, labelTable;
    QJsonArray index;
    std::map<std::string, int> used;
    for (const ArtifactRow& row : rows) {
        std::string base = safeFileName(row.meta.collection.empty() ? row.meta.inventory : row.meta.collection + "_" + row.meta.inventory);
        if (used[base]++) {
            base += '_';
            base += std::to_string(used[base]);
        }
        std::string meshFile;
        if (row.currentMesh) {
            meshFile = base + ext;
            for (const auto& f : exportArtifact(catalogue, row.id, folder / meshFile, options)) report.files.push_back(f);
            ++report.meshes;
            const LabelledMesh lm = labelledMesh(catalogue, row.id, options);
            for (auto& r : labelRows(row.meta.inventory, labelFigures(lm.mesh, lm.legend))) labelTable.push_back(std::move(r));
        }
        const std::string recordFile = base + ".json";
        writeText(folder / recordFile, artifactJson(catalogue, row));
        report.files.push_back(folder / recordFile);
        std::vector<std::string> line{row.meta.inventory, row.meta.collection, meshFile, recordFile};
        if (row.currentMesh) {
            char area[32], volume[32] = "";
            std::snprintf(area, sizeof area, "%.3f", row.currentMesh->area);
            if (row.currentMesh->volume) std::snprintf(volume, sizeof volume, "%.3f", *row.currentMesh->volume);
            line.insert(line.end(), {std::to_string(row.currentMesh->vertices), std::to_string(row.currentMesh->faces), area, volume});
        } else {
            line.insert(line.end(), {"", "", "", ""});
        }
        for (const std::string& name : standardFieldNames())
            if (name != "inventory" && name != "collection") line.push_back(fieldValue(row.meta, name));
        indexRows.push_back(std::move(line));
        QJsonObject entry = rowObject(row);
        entry.insert("mesh_file", q(meshFile));
        entry.insert("record_file", q(recordFile));
        index.append(entry);
        ++report.artifacts;
    }
    writeText(folder / "index.csv", formatCsv(header, indexRows));
    writeText(folder / "labels.csv", formatCsv(kLabelHeader, labelTable));
    writeText(folder / "index.json", dump(QJsonDocument(QJsonObject{{"artifacts", index}, {"count", static_cast<qint64>(rows.size())}})));
    for (const char* f : {"index.csv", "labels.csv", "index.json"}) report.files.push_back(folder / f);
    return report;
}

std::string artifactsJson(const std::vector<ArtifactRow>& rows) {
    QJsonArray a;
    for (const auto& r : rows) a.append(rowObject(r));
    return dump(QJsonDocument(a));
}

std::string artifactJson(Catalogue& catalogue, const ArtifactRow& row) {
    QJsonObject o = rowObject(row);
    QJsonArray meshes;
    for (const MeshInfo& m : catalogue.meshVersions(row.id)) meshes.append(meshObject(m));
    o.insert("mesh_versions", meshes);
    if (row.currentMesh) {
        if (const auto p = catalogue.provenance(row.id)) {
            QJsonArray stages;
            for (const auto& s : p->stages)
                stages.append(QJsonObject{{"stage", q(s.stage)}, {"options", embedded(s.optionsJson)}, {"figures", embedded(s.figuresJson)},
                                          {"lithoscan_version", q(s.version)}});
            o.insert("provenance", QJsonObject{{"session", q(p->sessionFolder)},
                                               {"scanned", q(p->sessionDate)},
                                               {"operator", q(p->operatorName)},
                                               {"device", q(p->device)},
                                               {"firmware", q(p->firmware)},
                                               {"calibration", embedded(p->calibrationJson)},
                                               {"placement", embedded(p->placementJson)},
                                               {"stages", stages}});
        }
        if (const auto c = catalogue.cloudInfo(row.id)) {
            o.insert("cloud", QJsonObject{{"points", static_cast<qint64>(c->points)},
                                          {"points_per_head", QJsonArray{static_cast<qint64>(c->pointsPerHead[0]), static_cast<qint64>(c->pointsPerHead[1]),
                                                                         static_cast<qint64>(c->pointsPerHead[2]), static_cast<qint64>(c->pointsPerHead[3])}},
                                          {"bounds_mm", boundsObject(c->bounds)}});
        }
    }
    QJsonObject annotations;
    for (const std::string& set : catalogue.annotationSets(row.id)) {
        QJsonArray versions;
        for (const auto& v : catalogue.annotationVersions(row.id, set))
            versions.append(QJsonObject{{"version", v.version}, {"mesh_version", v.meshVersion}, {"faces", static_cast<qint64>(v.faces)},
                                        {"labelled_faces", static_cast<qint64>(v.labelledFaces)}, {"author", q(v.author)},
                                        {"created", q(v.created)}, {"note", q(v.note)}});
        QJsonObject setObject{{"versions", versions}};
        if (row.currentMesh) {
            ExportOptions eo;
            eo.annotationSet = set;
            try {
                const LabelledMesh lm = labelledMesh(catalogue, row.id, eo);
                if (lm.mesh.hasFaceLabels()) {
                    QJsonArray labels;
                    for (const auto& f : labelFigures(lm.mesh, lm.legend)) labels.append(labelObject(f));
                    setObject.insert("labels", labels);
                }
            } catch (const InvalidArgument&) {
                // The set labels an earlier mesh version only: its versions are listed above.
            }
        }
        annotations.insert(q(set), setObject);
    }
    o.insert("annotations", annotations);
    return dump(QJsonDocument(o));
}

std::string infoJson(const CatalogueInfo& i) {
    return dump(QJsonDocument(QJsonObject{{"engine", q(i.engine)},
                                          {"location", q(i.location)},
                                          {"schema_version", i.schemaVersion},
                                          {"created_by", q(i.createdBy)},
                                          {"artifacts", static_cast<qint64>(i.artifacts)},
                                          {"meshes", static_cast<qint64>(i.meshes)},
                                          {"annotation_versions", static_cast<qint64>(i.annotationVersions)},
                                          {"sessions", static_cast<qint64>(i.sessions)}}));
}

std::string historyJson(const std::vector<HistoryEntry>& history) {
    QJsonArray a;
    for (const auto& h : history)
        a.append(QJsonObject{{"at", q(h.at)}, {"who", q(h.who)}, {"action", q(h.action)}, {"field", q(h.field)},
                             {"old", q(h.oldValue)}, {"new", q(h.newValue)}});
    return dump(QJsonDocument(a));
}

std::string checkJson(const CheckReport& r) {
    QJsonArray problems;
    for (const auto& p : r.problems) problems.append(q(p));
    return dump(QJsonDocument(QJsonObject{{"ok", r.ok()},
                                          {"problems", problems},
                                          {"artifacts", static_cast<qint64>(r.artifactsChecked)},
                                          {"meshes", static_cast<qint64>(r.meshesChecked)},
                                          {"annotation_versions", static_cast<qint64>(r.annotationVersionsChecked)}}));
}

}  // namespace lithoscan::cat
