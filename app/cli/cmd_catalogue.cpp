// lithoscan-cli catalogue create|info|check|add|list|show|edit|history|annotations|import|export
// (issue 14): the artifact catalogue from the command line. A catalogue is a .lithocat file or
// a postgresql:// URL. The work is in core/catalogue; this file parses and prints.
#include <iomanip>
#include <iostream>
#include <memory>

#include "catalogue/catalogue.h"
#include "catalogue/catalogue_transfer.h"
#include "cli/command.h"

namespace lithoscan::cli {
namespace {

struct Common {
    std::string catalogue, user;
    int busyTimeoutMs = 10000;
    bool readOnly = false, json = false;
};

void addCommon(CLI::App* cmd, Common& c, bool withJson = false) {
    cmd->add_option("catalogue", c.catalogue, "The catalogue: a .lithocat file, or postgresql://USER@HOST/DB")->required();
    cmd->add_option("--user", c.user, "Who the history names (default: the login name)");
    cmd->add_option("--busy-timeout", c.busyTimeoutMs, "Milliseconds to wait for another program's write (SQLite)")
        ->check(CLI::Range(0, 3600000))->capture_default_str();
    if (withJson) cmd->add_flag("--json", c.json, "Print JSON");
}

cat::Catalogue openCatalogue(const Common& c, bool readOnly = false) {
    cat::OpenOptions o;
    o.user = c.user;
    o.busyTimeoutMs = c.busyTimeoutMs;
    o.readOnly = readOnly || c.readOnly;
    return cat::Catalogue::open(c.catalogue, o);
}

// "FIELD=VALUE" (or "FIELD~VALUE" where `contains` is allowed).
cat::Filter parseAssignment(const std::string& text, bool allowContains) {
    const auto eq = text.find('=');
    const auto tilde = allowContains ? text.find('~') : std::string::npos;
    const auto at = std::min(eq, tilde);
    if (at == std::string::npos || at == 0)
        throw CLI::ValidationError(text, allowContains ? "write FIELD=VALUE or FIELD~TEXT" : "write FIELD=VALUE");
    return {text.substr(0, at), text.substr(at + 1), at == tilde};
}

std::vector<std::pair<std::string, std::string>> parseAssignments(const std::vector<std::string>& items) {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& s : items) {
        const cat::Filter f = parseAssignment(s, false);
        out.emplace_back(f.field, f.value);
    }
    return out;
}

std::string fixed(double v, int digits) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(digits) << v;
    return s.str();
}

void printRow(const cat::ArtifactRow& r) {
    std::cout << std::left << std::setw(16) << r.meta.inventory << std::setw(12) << r.meta.collection.substr(0, 11) << std::setw(18)
              << r.meta.site.substr(0, 17) << std::setw(12) << r.meta.material.substr(0, 11) << std::setw(12)
              << r.meta.typology.substr(0, 11) << std::right;
    if (r.currentMesh) {
        std::cout << std::setw(9) << r.currentMesh->faces << " faces  v" << r.currentMesh->version;
    } else {
        std::cout << "  (no mesh)";
    }
    std::cout << "\n";
}

void printArtifact(cat::Catalogue& c, const cat::ArtifactRow& r) {
    std::cout << "inventory    " << r.meta.inventory << "\n";
    for (const std::string& name : cat::standardFieldNames()) {
        const std::string v = cat::fieldValue(r.meta, name);
        if (name != "inventory" && !v.empty()) std::cout << std::left << std::setw(13) << name << v << "\n";
    }
    for (const auto& [k, v] : r.meta.fields) std::cout << std::left << std::setw(13) << k << v << "  (free field)\n";
    std::cout << "row version  " << r.rowVersion << " (modified " << r.modified << ")\n";
    for (const auto& m : c.meshVersions(r.id)) {
        std::cout << (m.current ? "mesh       * v" : "mesh         v") << m.version << ": " << m.vertices << " vertices, " << m.faces
                  << " faces, area " << fixed(m.area, 1) << " mm2";
        if (m.volume) std::cout << ", volume " << fixed(*m.volume, 1) << " mm3";
        std::cout << ", " << m.source << ", " << m.created << "\n";
    }
    if (r.currentMesh) {
        if (const auto cl = c.cloudInfo(r.id))
            std::cout << "cloud        " << cl->points << " points (A " << cl->pointsPerHead[0] << ", B " << cl->pointsPerHead[1] << ", C "
                      << cl->pointsPerHead[2] << ", D " << cl->pointsPerHead[3] << ")\n";
        if (const auto p = c.provenance(r.id)) {
            if (!p->sessionFolder.empty()) std::cout << "scanned      " << p->sessionFolder << " (" << p->device << ", " << p->firmware << ")\n";
            std::cout << "stages      ";
            for (const auto& s : p->stages) std::cout << " " << s.stage;
            std::cout << "\n";
        }
    }
    for (const std::string& set : c.annotationSets(r.id)) {
        const auto versions = c.annotationVersions(r.id, set);
        if (versions.empty()) continue;
        const auto& last = versions.back();
        std::cout << "annotations  " << set << ": " << versions.size() << " versions, newest v" << last.version << " by " << last.author
                  << " (" << last.labelledFaces << " of " << last.faces << " faces labelled)\n";
    }
}

void addCreate(CLI::App& parent) {
    auto c = std::make_shared<Common>();
    CLI::App* cmd = parent.add_subcommand("create", "Make a new, empty catalogue (a .lithocat file, or in an existing PostgreSQL database)");
    addCommon(cmd, *c);
    cmd->callback([c] {
        cat::OpenOptions o;
        o.user = c->user;
        cat::Catalogue cat = cat::Catalogue::create(c->catalogue, o);
        const auto i = cat.info();
        std::cout << "created " << i.engine << " catalogue " << i.location << " (schema version " << i.schemaVersion << ")\n";
    });
}

void addInfo(CLI::App& parent) {
    auto c = std::make_shared<Common>();
    CLI::App* cmd = parent.add_subcommand("info", "What a catalogue holds: engine, schema version, counts");
    addCommon(cmd, *c, true);
    cmd->callback([c] {
        cat::Catalogue cat = openCatalogue(*c, true);
        const auto i = cat.info();
        if (c->json) {
            std::cout << cat::infoJson(i);
            return;
        }
        std::cout << i.engine << " catalogue " << i.location << "\n  schema version " << i.schemaVersion << " (made by Lithoscan "
                  << i.createdBy << ")\n  " << i.artifacts << " artifacts, " << i.meshes << " mesh versions, " << i.annotationVersions
                  << " annotation versions, " << i.sessions << " scan sessions\n";
    });
}

void addCheck(CLI::App& parent) {
    auto c = std::make_shared<Common>();
    CLI::App* cmd = parent.add_subcommand("check", "Check the catalogue's integrity and invariants (exit 3 when a problem is found)");
    addCommon(cmd, *c, true);
    cmd->callback([c] {
        cat::Catalogue cat = openCatalogue(*c, true);
        const auto r = cat.check();
        if (c->json) {
            std::cout << cat::checkJson(r);
        } else if (r.ok()) {
            std::cout << "ok: " << r.artifactsChecked << " artifacts, " << r.meshesChecked << " meshes, " << r.annotationVersionsChecked
                      << " annotation versions checked\n";
        } else {
            std::cout << r.problems.size() << " problems:\n";
            for (const auto& p : r.problems) std::cout << "  " << p << "\n";
        }
        if (!r.ok()) throw ExitCode{3};
    });
}

void addAdd(CLI::App& parent) {
    struct Opt : Common {
        std::string inventory, collection;
        std::vector<std::string> set;
    };
    auto o = std::make_shared<Opt>();
    CLI::App* cmd = parent.add_subcommand("add", "Add an artifact by its inventory number, with metadata");
    addCommon(cmd, *o);
    cmd->add_option("--inventory", o->inventory, "Its inventory number (unique within the collection)")->required();
    cmd->add_option("--collection", o->collection, "Its collection");
    cmd->add_option("--set", o->set, "FIELD=VALUE: site, context, square, material, class, description, finder, find_date, storage, "
                                     "notes, or a free field of your own");
    cmd->callback([o] {
        cat::Catalogue cat = openCatalogue(*o);
        cat::ArtifactMetadata m;
        m.inventory = o->inventory;
        m.collection = o->collection;
        for (const auto& [k, v] : parseAssignments(o->set)) {
            if (k == "inventory" || k == "collection") throw CLI::ValidationError("--set", "use --inventory and --collection for " + k);
            cat::setFieldValue(m, k, v);
        }
        cat.addArtifact(m);
        std::cout << "added " << m.inventory << "\n";
    });
}

void addList(CLI::App& parent) {
    struct Opt : Common {
        std::vector<std::string> filters;
    };
    auto o = std::make_shared<Opt>();
    CLI::App* cmd = parent.add_subcommand("list", "List artifacts, filtered by any field");
    addCommon(cmd, *o, true);
    cmd->add_option("--filter", o->filters, "FIELD=VALUE (exact) or FIELD~TEXT (contains, any case); several combine with AND");
    cmd->callback([o] {
        cat::Catalogue cat = openCatalogue(*o, true);
        std::vector<cat::Filter> filters;
        for (const auto& f : o->filters) filters.push_back(parseAssignment(f, true));
        const auto rows = cat.list(filters);
        if (o->json) {
            std::cout << cat::artifactsJson(rows);
            return;
        }
        std::cout << std::left << std::setw(16) << "inventory" << std::setw(12) << "collection" << std::setw(18) << "site" << std::setw(12)
                  << "material" << std::setw(12) << "class" << std::right << std::setw(9) << "mesh" << "\n";
        for (const auto& r : rows) printRow(r);
        std::cout << rows.size() << " artifacts\n";
    });
}

// The options that name one artifact.
struct One : Common {
    std::string inventory, collection;
};
void addOne(CLI::App* cmd, One& o, bool withJson) {
    addCommon(cmd, o, withJson);
    cmd->add_option("inventory", o.inventory, "The artifact's inventory number")->required();
    cmd->add_option("--collection", o.collection, "Its collection, where several use the number");
}

void addShow(CLI::App& parent) {
    auto o = std::make_shared<One>();
    CLI::App* cmd = parent.add_subcommand("show", "An artifact's metadata, mesh versions, provenance and annotations");
    addOne(cmd, *o, true);
    cmd->callback([o] {
        cat::Catalogue cat = openCatalogue(*o, true);
        const auto row = cat.artifact(o->inventory, o->collection);
        if (o->json) std::cout << cat::artifactJson(cat, row);
        else printArtifact(cat, row);
    });
}

void addEdit(CLI::App& parent) {
    struct Opt : One {
        std::vector<std::string> set;
        std::int64_t basedOn = 0;
    };
    auto o = std::make_shared<Opt>();
    CLI::App* cmd = parent.add_subcommand("edit", "Change an artifact's metadata (each change goes into its history)");
    addOne(cmd, *o, false);
    cmd->add_option("--set", o->set, "FIELD=VALUE (an empty VALUE removes a free field)")->required();
    cmd->add_option("--based-on", o->basedOn, "The row version you edited (from show): refused if someone changed it since");
    cmd->callback([o] {
        cat::Catalogue cat = openCatalogue(*o);
        const auto row = cat.artifact(o->inventory, o->collection);
        const auto v = cat.editArtifact(row.id, parseAssignments(o->set), o->basedOn);
        std::cout << "saved " << row.meta.inventory << " (row version " << v << ")\n";
    });
}

void addHistory(CLI::App& parent) {
    auto o = std::make_shared<One>();
    CLI::App* cmd = parent.add_subcommand("history", "Who changed what of an artifact, and when");
    addOne(cmd, *o, true);
    cmd->callback([o] {
        cat::Catalogue cat = openCatalogue(*o, true);
        const auto h = cat.history(cat.artifact(o->inventory, o->collection).id);
        if (o->json) {
            std::cout << cat::historyJson(h);
            return;
        }
        for (const auto& e : h) {
            std::cout << e.at << "  " << std::left << std::setw(12) << e.who << e.action;
            if (!e.field.empty()) std::cout << " " << e.field;
            if (!e.oldValue.empty() || !e.newValue.empty()) std::cout << ": '" << e.oldValue << "' -> '" << e.newValue << "'";
            std::cout << "\n";
        }
    });
}

void addAnnotations(CLI::App& parent) {
    struct Opt : One {
        std::string set = "scars";
        std::vector<int> compare;
        int restore = 0;
    };
    auto o = std::make_shared<Opt>();
    CLI::App* cmd = parent.add_subcommand("annotations", "An artifact's annotation sets and versions; compare or restore versions");
    addOne(cmd, *o, false);
    cmd->add_option("--set", o->set, "The annotation set")->capture_default_str();
    cmd->add_option("--compare", o->compare, "Two versions to compare")->expected(2);
    cmd->add_option("--restore", o->restore, "Save this version again as the newest");
    cmd->callback([o] {
        cat::Catalogue cat = openCatalogue(*o, o->restore == 0);
        const auto id = cat.artifact(o->inventory, o->collection).id;
        if (o->compare.size() == 2) {
            const auto d = cat.compareAnnotations(id, o->set, o->compare[0], o->compare[1]);
            std::cout << d.changedFaces << " faces differ between v" << o->compare[0] << " and v" << o->compare[1] << "\n";
            for (const auto& ch : d.changes) std::cout << "  label " << ch.label << ": +" << ch.gained << " -" << ch.lost << " faces\n";
            return;
        }
        if (o->restore) {
            const auto v = cat.restoreAnnotations(id, o->set, o->restore);
            std::cout << "restored v" << o->restore << " of " << o->set << " as v" << v.version << "\n";
            return;
        }
        for (const std::string& s : cat.annotationSets(id)) {
            std::cout << s << ":\n";
            for (const auto& v : cat.annotationVersions(id, s))
                std::cout << "  v" << v.version << "  mesh v" << v.meshVersion << "  " << v.labelledFaces << "/" << v.faces << " faces labelled  "
                          << v.author << "  " << v.created << (v.note.empty() ? "" : "  " + v.note) << "\n";
        }
    });
}

void addImport(CLI::App& parent) {
    struct Opt : Common {
        std::string file, metadata;
        std::vector<std::string> map;
        cat::ImportOptions import;
    };
    auto o = std::make_shared<Opt>();
    CLI::App* cmd = parent.add_subcommand(
        "import", "Import a mesh or point cloud made elsewhere (PLY labels become an annotation set), or a CSV register of metadata");
    addCommon(cmd, *o);
    cmd->add_option("file", o->file, "A mesh (PLY, OBJ, OFF, STL, OM), a point cloud (PLY, XYZ, PCD, ...) or a .csv register")
        ->required()->check(CLI::ExistingFile);
    cmd->add_option("--inventory", o->import.inventory, "Its inventory number (default: from the file or the register)");
    cmd->add_option("--collection", o->import.collection, "Its collection");
    cmd->add_option("--metadata", o->metadata, "A CSV register with this file's row (matched by --inventory or a 'file' column)")
        ->check(CLI::ExistingFile);
    cmd->add_option("--map", o->map, "COLUMN=FIELD: which register column holds which field");
    cmd->add_option("--set", o->import.annotationSet, "The annotation set that a PLY's face labels go into")->capture_default_str();
    cmd->callback([o] {
        cat::Catalogue cat = openCatalogue(*o);
        o->import.columnMap = parseAssignments(o->map);
        std::string ext = std::filesystem::path(o->file).extension().string();
        for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        if (ext == ".csv" && o->metadata.empty()) {
            const auto r = cat::importMetadataCsv(cat, o->file, o->import.columnMap);
            std::cout << "register " << o->file << ": " << r.added << " added, " << r.updated << " updated, " << r.unchanged << " unchanged\n";
            return;
        }
        if (!o->metadata.empty()) o->import.metadataCsv = o->metadata;
        const auto r = cat::importFile(cat, o->file, o->import);
        std::cout << "imported " << o->file << " as " << r.inventory << (r.createdArtifact ? " (new artifact)" : "") << ": mesh v"
                  << r.mesh.version << ", " << r.mesh.faces << " faces" << (r.reconstructed ? ", reconstructed from its points" : "");
        if (r.facesRefused) std::cout << ", " << r.facesRefused << " degenerate faces dropped";
        if (r.annotations) std::cout << "; labels as " << r.annotations->set << " v" << r.annotations->version;
        std::cout << "\n";
    });
}

void addExport(CLI::App& parent) {
    struct Opt : Common {
        std::string inventory, collection, output, format = "ply";
        std::vector<std::string> filters;
        bool all = false;
        int meshVersion = 0, annotationVersion = 0;
        cat::ExportOptions exp;
    };
    auto o = std::make_shared<Opt>();
    CLI::App* cmd = parent.add_subcommand("export", "Export an artifact (format by extension: ply obj stl off glb om json csv), or "
                                                    "a selection into a folder with an index");
    addCommon(cmd, *o);
    cmd->add_option("inventory", o->inventory, "The artifact's inventory number (or use --all / --filter)");
    cmd->add_option("-o,--output", o->output, "The file (one artifact) or the folder (--all, --filter)")->required();
    cmd->add_option("--collection", o->collection, "Its collection, where several use the number");
    cmd->add_flag("--all", o->all, "Export every artifact into the folder");
    cmd->add_option("--filter", o->filters, "FIELD=VALUE or FIELD~TEXT: export the matching artifacts into the folder");
    cmd->add_option("--format", o->format, "The mesh format of a folder export")->capture_default_str();
    cmd->add_option("--set", o->exp.annotationSet, "The annotation set whose labels go out")->capture_default_str();
    cmd->add_option("--annotation-version", o->annotationVersion, "That set's version (default: the newest on the mesh)");
    cmd->add_option("--mesh-version", o->meshVersion, "The mesh version (default: the current one)");
    cmd->callback([o] {
        cat::Catalogue cat = openCatalogue(*o, true);
        if (o->meshVersion) o->exp.meshVersion = o->meshVersion;
        if (o->annotationVersion) o->exp.annotationVersion = o->annotationVersion;
        if (o->all || !o->filters.empty()) {
            if (!o->inventory.empty()) throw CLI::ValidationError("export", "give an inventory number, or --all / --filter, not both");
            std::vector<cat::Filter> filters;
            for (const auto& f : o->filters) filters.push_back(parseAssignment(f, true));
            const auto rows = cat.list(filters);
            const auto r = cat::exportArtifacts(cat, rows, o->output, o->format, o->exp);
            std::cout << "exported " << r.artifacts << " artifacts (" << r.meshes << " meshes) into " << o->output << " with index.csv and index.json\n";
            return;
        }
        if (o->inventory.empty()) throw CLI::ValidationError("export", "name an artifact by its inventory number, or use --all / --filter");
        const auto row = cat.artifact(o->inventory, o->collection);
        for (const auto& f : cat::exportArtifact(cat, row.id, o->output, o->exp)) std::cout << "wrote " << f.string() << "\n";
    });
}

}  // namespace

void addCatalogueCommand(CLI::App& root) {
    CLI::App* cmd = root.add_subcommand("catalogue", "The artifact catalogue: create, list, show, edit, import and export artifacts");
    cmd->require_subcommand(1);
    addCreate(*cmd);
    addInfo(*cmd);
    addCheck(*cmd);
    addAdd(*cmd);
    addList(*cmd);
    addShow(*cmd);
    addEdit(*cmd);
    addHistory(*cmd);
    addAnnotations(*cmd);
    addImport(*cmd);
    addExport(*cmd);
    auto topic = std::make_shared<std::vector<std::string>>();
    CLI::App* help = cmd->add_subcommand("help", "Show help for catalogue or one of its commands");
    help->add_option("command", *topic, "The command to explain");
    help->callback([cmd, topic] {
        if (topic->empty()) {
            std::cout << cmd->help();
            return;
        }
        for (CLI::App* sub : cmd->get_subcommands({}))
            if (sub->get_name() == topic->front()) {
                std::cout << sub->help();
                return;
            }
        throw CLI::ValidationError("help", "no catalogue command named '" + topic->front() + "'");
    });
}

}  // namespace lithoscan::cli
