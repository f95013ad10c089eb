// Import into the catalogue (catalogue_transfer.h): CSV registers, meshes and point clouds made
// elsewhere, and the board pipeline's artifacts.
#include <algorithm>
#include <cctype>
#include <map>
#include <set>

#include "catalogue/catalogue_transfer.h"
#include "catalogue/json_text.h"
#include "io/mesh_io.h"
#include "io/ply_comments.h"
#include "reconstruction/reconstruction.h"
#include "repair/fill_holes.h"

namespace lithoscan::cat {
namespace {

// "Inv. No." -> "invno": lower case letters and digits only.
std::string squash(const std::string& s) {
    std::string out;
    for (unsigned char ch : s)
        if (std::isalnum(ch)) out += static_cast<char>(std::tolower(ch));
    return out;
}

const std::map<std::string, std::string>& aliases() {
    static const std::map<std::string, std::string> a{
        {"inventory", "inventory"}, {"inventorynumber", "inventory"}, {"inventoryno", "inventory"}, {"invno", "inventory"},
        {"invnr", "inventory"},     {"inv", "inventory"},             {"number", "inventory"},      {"id", "inventory"},
        {"collection", "collection"}, {"site", "site"},               {"context", "context"},       {"layer", "context"},
        {"stratum", "context"},     {"square", "square"},             {"material", "material"},     {"rawmaterial", "material"},
        {"class", "class"},         {"type", "class"},                {"typology", "class"},        {"description", "description"},
        {"finder", "finder"},       {"foundby", "finder"},            {"finddate", "find_date"},    {"datefound", "find_date"},
        {"date", "find_date"},      {"storage", "storage"},           {"location", "storage"},      {"storagelocation", "storage"},
        {"notes", "notes"},         {"note", "notes"},                {"remarks", "notes"},         {"file", "file"},
        {"filename", "file"},       {"mesh", "file"},
    };
    return a;
}

bool hasFaces(FileFormat f) { return formatHoldsFaces(f); }

}  // namespace

ColumnMapping mapColumns(const std::vector<std::string>& header, const std::vector<std::pair<std::string, std::string>>& explicitMap) {
    ColumnMapping m;
    for (const std::string& column : header) {
        std::string field;
        for (const auto& [from, to] : explicitMap)
            if (from == column || squash(from) == squash(column)) field = to;
        if (field.empty()) {
            const auto it = aliases().find(squash(column));
            field = it != aliases().end() ? it->second : column;
        }
        m.fieldOfColumn.push_back(field);
    }
    return m;
}

ArtifactMetadata metadataFromRow(const ColumnMapping& mapping, const std::vector<std::string>& row) {
    ArtifactMetadata meta;
    for (std::size_t i = 0; i < mapping.fieldOfColumn.size() && i < row.size(); ++i) {
        const std::string& field = mapping.fieldOfColumn[i];
        if (field == "file" || row[i].empty()) continue;
        setFieldValue(meta, field, row[i]);
    }
    return meta;
}

CsvImportReport importMetadataCsv(Catalogue& catalogue, const std::filesystem::path& csv,
                                  const std::vector<std::pair<std::string, std::string>>& explicitMap) {
    const CsvTable table = readCsv(csv);
    const ColumnMapping mapping = mapColumns(table.header, explicitMap);
    if (std::find(mapping.fieldOfColumn.begin(), mapping.fieldOfColumn.end(), "inventory") == mapping.fieldOfColumn.end())
        throw InvalidArgument(csv.string() + ": no column holds the inventory number (name it 'inventory', or map one with COLUMN=inventory)");
    CsvImportReport report;
    std::set<std::pair<std::string, std::string>> seen;
    catalogue.transaction([&] {
        for (std::size_t r = 0; r < table.rows.size(); ++r) {
            const ArtifactMetadata meta = metadataFromRow(mapping, table.rows[r]);
            const std::string where = csv.string() + ": data row " + std::to_string(r + 1);
            if (meta.inventory.empty()) throw InvalidArgument(where + " has no inventory number: nothing was imported");
            if (!seen.emplace(meta.collection, meta.inventory).second)
                throw InvalidArgument(where + " repeats inventory number " + meta.inventory + ": nothing was imported");
            const auto id = catalogue.findArtifact(meta.inventory, meta.collection);
            if (!id) {
                catalogue.addArtifact(meta);
                ++report.added;
                continue;
            }
            const ArtifactRow existing = catalogue.artifactById(*id);
            std::vector<std::pair<std::string, std::string>> changes;
            for (std::size_t i = 0; i < mapping.fieldOfColumn.size(); ++i) {
                const std::string& field = mapping.fieldOfColumn[i];
                if (field == "file" || field == "inventory" || field == "collection" || table.rows[r][i].empty()) continue;
                if (fieldValue(existing.meta, field) != table.rows[r][i]) changes.emplace_back(field, table.rows[r][i]);
            }
            if (changes.empty()) {
                ++report.unchanged;
            } else {
                catalogue.editArtifact(*id, changes);
                ++report.updated;
            }
        }
    });
    return report;
}

ImportReport importFile(Catalogue& catalogue, const std::filesystem::path& file, const ImportOptions& options) {
    const FileFormat format = formatFromPath(file);
    ImportReport report;

    // Metadata: the PLY's own comments, then the register's row, then the options.
    ArtifactMetadata meta;
    Legend legend;
    if (format == FileFormat::Ply) {
        const auto comments = io::readPlyComments(file);
        for (const auto& [k, v] : metadataFromPlyComments(comments)) setFieldValue(meta, k, v);
        legend = legendFromPlyComments(comments);
    }
    if (options.metadataCsv) {
        const CsvTable table = readCsv(*options.metadataCsv);
        const ColumnMapping mapping = mapColumns(table.header, options.columnMap);
        const auto fileColumn = std::find(mapping.fieldOfColumn.begin(), mapping.fieldOfColumn.end(), "file");
        const auto invColumn = std::find(mapping.fieldOfColumn.begin(), mapping.fieldOfColumn.end(), "inventory");
        bool found = false;
        for (const auto& row : table.rows) {
            const bool byFile = fileColumn != mapping.fieldOfColumn.end() &&
                                std::filesystem::path(row[static_cast<std::size_t>(fileColumn - mapping.fieldOfColumn.begin())]).filename() ==
                                    file.filename();
            const bool byNumber = !options.inventory.empty() && invColumn != mapping.fieldOfColumn.end() &&
                                  row[static_cast<std::size_t>(invColumn - mapping.fieldOfColumn.begin())] == options.inventory;
            if (!byFile && !byNumber) continue;
            for (const auto& [k, v] : metadataFromRow(mapping, row).fields) meta.fields[k] = v;
            const ArtifactMetadata fromRow = metadataFromRow(mapping, row);
            for (const std::string& name : standardFieldNames())
                if (!fieldValue(fromRow, name).empty()) setFieldValue(meta, name, fieldValue(fromRow, name));
            found = true;
            break;
        }
        if (!found)
            throw InvalidArgument(options.metadataCsv->string() + " has no row for " +
                                  (options.inventory.empty() ? file.filename().string() + " (in a 'file' column)" : "inventory number " + options.inventory));
    }
    if (!options.inventory.empty()) meta.inventory = options.inventory;
    if (!options.collection.empty()) meta.collection = options.collection;
    if (meta.inventory.empty()) meta.inventory = file.stem().string();
    report.inventory = meta.inventory;

    // The surface: a mesh as it is, or a cloud reconstructed (seed paper section III).
    std::optional<TriMesh> tri;
    std::optional<PointCloud> cloud;
    std::vector<std::int32_t> labels;
    bool fileHasLabels = false;
    Provenance provenance;
    provenance.stages.push_back({"import", jsonObjectOfStrings({{"file", std::filesystem::absolute(file).string()}}),
                                 jsonObjectOfStrings({{"format", formatName(format)}}), ""});
    if (format == FileFormat::Om) {
        tri = readTriMesh(file);
        fileHasLabels = true;
    } else {
        IndexedMesh mesh = hasFaces(format) ? readMesh(file) : IndexedMesh{readPointCloud(file), {}, {}};
        if (mesh.triangles.empty()) {
            if (mesh.vertices.size() < 4) throw IoError(file, "holds neither faces nor enough points to make a surface");
            cloud = mesh.vertices.clone();
            recon::ReconstructionReport rr;
            mesh = recon::reconstruct(*cloud, {}, &rr);
            const repair::HoleFillingReport hr = repair::fillHoles(mesh);
            report.reconstructed = true;
            provenance.stages.push_back({"reconstruction", "{}", "{\"triangles\": " + std::to_string(rr.triangles) + "}", ""});
            provenance.stages.push_back({"hole_filling", "{}",
                                         "{\"holes_found\": " + std::to_string(hr.holesFound) +
                                             ", \"holes_filled\": " + std::to_string(hr.holesFilled) + "}",
                                         ""});
        } else {
            fileHasLabels = mesh.hasFaceLabels();
        }
        TriMeshConversion conversion;
        tri = toTriMesh(mesh, &conversion);
        report.facesRefused = conversion.droppedDegenerateFaces;
    }
    if (fileHasLabels) {
        labels.reserve(tri->n_faces());
        for (auto f : tri->faces()) labels.push_back(tri->faceLabel(f));
        fileHasLabels = std::any_of(labels.begin(), labels.end(), [](std::int32_t l) { return l != 0; });
    }

    catalogue.transaction([&] {
        const auto existing = catalogue.findArtifact(meta.inventory, meta.collection);
        report.createdArtifact = !existing;
        report.artifactId = existing ? *existing : catalogue.addArtifact(meta);
        report.mesh = catalogue.storeMesh(report.artifactId, *tri, "import:" + file.filename().string());
        if (cloud) catalogue.storeCloud(report.artifactId, *cloud);
        catalogue.storeProvenance(report.artifactId, provenance);
        if (fileHasLabels) {
            AnnotationSet set;
            set.name = options.annotationSet;
            set.faceLabels = labels;
            set.legend = legend;
            // Values without a legend entry get the default meaning, so that the set shows.
            for (const LabelDef& d : defaultLegend(labels))
                if (!findLabel(set.legend, d.value)) set.legend.push_back(d);
            report.annotations = catalogue.saveAnnotations(report.artifactId, set, "imported from " + file.filename().string());
        }
    });
    return report;
}

std::string formatInventory(const std::string& pattern, int n) {
    const auto open = pattern.find("{n");
    const auto close = open == std::string::npos ? std::string::npos : pattern.find('}', open);
    if (close == std::string::npos) throw InvalidArgument("numbering pattern '" + pattern + "' has no {n} (e.g. 2026-LS-{n:04})");
    const std::string spec = pattern.substr(open + 2, close - open - 2);
    int width = 0;
    if (!spec.empty()) {
        if (spec.size() < 2 || spec[0] != ':' || !std::all_of(spec.begin() + 1, spec.end(), ::isdigit))
            throw InvalidArgument("numbering pattern '" + pattern + "': write {n} or {n:WIDTH}, e.g. {n:04}");
        width = std::stoi(spec.substr(1));
    }
    std::string number = std::to_string(n);
    if (static_cast<int>(number.size()) < width) number.insert(0, static_cast<std::size_t>(width) - number.size(), '0');
    return pattern.substr(0, open) + number + pattern.substr(close + 1);
}

StoredArtifact storeProcessedArtifact(Catalogue& catalogue, const ProcessedArtifact& a) {
    if (!a.mesh) throw InvalidArgument("storing artifact " + a.meta.inventory + ": no mesh");
    const TriMesh tri = toTriMesh(*a.mesh);
    StoredArtifact out;
    catalogue.transaction([&] {
        const auto existing = catalogue.findArtifact(a.meta.inventory, a.meta.collection);
        out.created = !existing;
        out.artifactId = existing ? *existing : catalogue.addArtifact(a.meta);
        out.mesh = catalogue.storeMesh(out.artifactId, tri, "pipeline");
        if (a.cloud) catalogue.storeCloud(out.artifactId, *a.cloud);
        catalogue.storeProvenance(out.artifactId, a.provenance);
    });
    return out;
}

}  // namespace lithoscan::cat
