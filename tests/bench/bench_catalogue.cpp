// The catalogue's speed (issue 14), on SQLite and on a PostgreSQL server that the benchmark
// starts itself (tests/support/pg_test_server.sh): storing and loading a 300k-triangle mesh
// with its labels (target: at most 0.2 s each way), and listing 10,000 artifacts with two
// filters (target: at most 50 ms). Prints the median of several runs and its ratio to the
// target; it passes or fails nothing.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <QSqlDatabase>
#include <QSqlError>
#include <QSqlQuery>
#include <QUrl>
#include <QUrlQuery>

#include "bench_support_table.h"
#include "catalogue/catalogue.h"
#include "synthetic/stone_tool.h"

namespace {

using namespace lithoscan;
namespace fs = std::filesystem;

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

double timed(const std::function<void()>& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A hand axe fine enough to have at least `faces` triangles, its faces labelled by scar.
IndexedMesh toolWithFaces(std::size_t faces) {
    synth::ToolOptions o;
    o.type = synth::ToolType::Handaxe;
    o.seed = 3;
    o.targetEdge = 1.0;
    IndexedMesh m = std::move(synth::makeStoneTool(o).mesh);
    o.targetEdge *= std::sqrt(static_cast<double>(m.triangles.size()) / static_cast<double>(faces)) * 0.98;
    return std::move(synth::makeStoneTool(o).mesh);
}

double mean(const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0 : s / static_cast<double>(v.size());
}

struct Figures {
    double store = 0, load = 0, list = 0, storeMean = 0, loadMean = 0;
    std::size_t listed = 0;
};

Figures measure(const std::string& location, const TriMesh& mesh, const std::vector<std::int32_t>& labels) {
    Figures f;
    cat::Catalogue c = cat::Catalogue::create(location);
    // 10,000 artifacts of 20 sites and 8 materials, in one transaction (not timed).
    const char* materials[] = {"flint", "chert", "quartzite", "obsidian", "basalt", "jasper", "quartz", "radiolarite"};
    c.transaction([&] {
        for (int i = 0; i < 10000; ++i) {
            cat::ArtifactMetadata m;
            m.inventory = "B-" + std::to_string(100000 + i);
            m.collection = "bench";
            m.site = "Site " + std::to_string(i % 20);
            m.material = materials[i % 8];
            m.typology = i % 3 ? "flake" : "blade";
            m.fields["weight_g"] = std::to_string(10 + i % 90);
            c.addArtifact(m);
        }
    });
    const auto id = *c.findArtifact("B-100000", "bench");
    std::vector<double> store, load, list;
    for (int run = 0; run < 5; ++run) {
        store.push_back(timed([&] {
            c.transaction([&] {
                c.storeMesh(id, mesh, "bench");
                cat::AnnotationSet set;
                set.faceLabels = labels;
                set.legend = cat::defaultLegend(labels);
                c.saveAnnotations(id, set);
            });
        }));
        load.push_back(timed([&] {
            const TriMesh back = c.loadMesh(id);
            const cat::AnnotationSet set = c.loadAnnotations(id, "scars");
            if (back.n_faces() != mesh.n_faces() || set.faceLabels.size() != labels.size()) std::abort();
        }));
        list.push_back(timed([&] { f.listed = c.list({{"site", "Site 7"}, {"material", "obsidian"}}).size(); }));
    }
    f.store = median(store);
    f.load = median(load);
    f.storeMean = mean(store);  // the mean carries the occasional WAL checkpoint the median may skip
    f.loadMean = mean(load);
    f.list = median(list);
    return f;
}

// The PostgreSQL server of the tests' script, in a folder of its own; stopped at exit.
struct Server {
    fs::path dir;
    std::string url;
    explicit Server(const fs::path& script) : dir(fs::temp_directory_path() / "lithoscan-bench-postgres") {
        const std::string cmd = "bash '" + script.string() + "' start '" + dir.string() + "' >/dev/null";
        if (std::system(cmd.c_str()) != 0) return;
        std::ifstream in(dir / "url");
        std::getline(in, url);
    }
    ~Server() { std::system(("bash '" + (fs::path(LITHOSCAN_PG_SCRIPT)).string() + "' stop '" + dir.string() + "' >/dev/null").c_str()); }
    // The URL of a new database `name` on the server.
    std::string database(const std::string& name) const {
        QUrl u(QString::fromStdString(url));
        {
            QSqlDatabase db = QSqlDatabase::addDatabase("QPSQL", "bench-admin");
            db.setHostName(QUrlQuery(u).queryItemValue("host", QUrl::FullyDecoded));
            db.setPort(u.port(5432));
            db.setUserName(u.userName());
            db.setDatabaseName("postgres");
            if (!db.open()) return {};
            QSqlQuery q(db);
            q.exec("SET client_min_messages = WARNING");
            q.exec(QString::fromStdString("DROP DATABASE IF EXISTS " + name));
            if (!q.exec(QString::fromStdString("CREATE DATABASE " + name))) return {};
            db.close();
        }
        QSqlDatabase::removeDatabase("bench-admin");
        u.setPath(QString::fromStdString("/" + name));
        return u.toString().toStdString();
    }
};

}  // namespace

int main(int argc, char** argv) {
    const bool markdown = argc > 1 && std::string(argv[1]) == "--markdown";
    const IndexedMesh tool = toolWithFaces(300000);
    const TriMesh mesh = toTriMesh(tool);
    std::printf("mesh: a hand axe of %s vertices and %s triangles with per-face scar labels\n",
                bench::withThousands(mesh.n_vertices()).c_str(), bench::withThousands(mesh.n_faces()).c_str());

    bench::Table table("Catalogue (median of 5; targets: store and load at most 0.2 s, list at most 50 ms)",
                       {{"engine", true}, {"store mesh + labels", false}, {"vs 0.2 s", false}, {"mean", false},
                        {"load mesh + labels", false}, {"vs 0.2 s", false}, {"mean", false}, {"list 10,000 with 2 filters", false},
                        {"vs 50 ms", false}, {"rows", false}});
    const auto row = [&](const std::string& engine, const Figures& f) {
        table.addRow({engine, bench::seconds(f.store), bench::format("%.2f", f.store / 0.2), bench::seconds(f.storeMean),
                      bench::seconds(f.load), bench::format("%.2f", f.load / 0.2), bench::seconds(f.loadMean),
                      bench::format("%.1f ms", f.list * 1e3), bench::format("%.2f", f.list / 0.05), std::to_string(f.listed)});
    };

    const fs::path folder = fs::temp_directory_path() / "lithoscan-bench-catalogue";
    fs::remove_all(folder);
    fs::create_directories(folder);
    row("SQLite", measure((folder / "bench.lithocat").string(), mesh, tool.faceLabels));
    fs::remove_all(folder);

    Server server(LITHOSCAN_PG_SCRIPT);
    const std::string url = server.url.empty() ? std::string() : server.database("bench_catalogue");
    if (url.empty()) {
        table.addNote("PostgreSQL: the server could not be started (tests/support/pg_test_server.sh); no figures");
    } else {
        row("PostgreSQL (unix socket)", measure(url, mesh, tool.faceLabels));
    }
    table.addNote("store: a new mesh version (OpenMesh OM blob, labels as its property) and a new annotation-set version, one transaction");
    table.addNote("load: the current mesh (OM read, checked, normals recomputed) and the newest annotation version");
    table.print(stdout, markdown);
    return 0;
}
