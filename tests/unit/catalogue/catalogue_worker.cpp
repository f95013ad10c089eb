// catalogue_worker: a test-only program that test_catalogue_processes.cpp runs as child
// processes, to test the catalogue's safety guarantees (issue 14, "Safety") with real processes:
// saves killed half-way, a second writer waiting for the first, stale edits from two programs.
// Every line it prints is flushed at once, so a parent that kills it knows what it had done.
//
//   catalogue_worker store-loop CAT INVENTORY COUNT [--grid N]
//       COUNT saves, each ONE Catalogue::transaction: notes = "save N", a new mesh version and an
//       annotation version on it (N = the number of mesh versions after the save). Prints
//       "start M" (mesh versions found), then per save "saving N" and, once the commit
//       returned, "committed N".
//   catalogue_worker hold-lock CAT INVENTORY SECONDS [--value V]
//       In one transaction sets notes = V (default "held"), prints "locked", sleeps, prints
//       "committing", commits, prints "released".
//   catalogue_worker edit CAT INVENTORY FIELD VALUE BASED_ON_ROW_VERSION [--go-file PATH]
//       Prints "ok NEWVERSION" (exit 0), "conflict: MESSAGE" (exit 3) or "busy: MESSAGE"
//       (exit 4). With --go-file it opens the catalogue, prints "ready" and waits until PATH
//       exists before it edits (so that two editors start at the same moment).
//   catalogue_worker read-version CAT INVENTORY
//       Prints "version V", the artifact's row version.
//   catalogue_worker create CAT INVENTORY
//       Creates the catalogue with the artifact, its notes "save 0" (for trying the worker by hand).
// Options for all: --busy-timeout MS (SQLite), --user NAME (who the history names).
// Exit codes: 0 done, 1 another catalogue error ("error: MESSAGE"), 2 bad arguments, 3 Conflict,
// 4 Busy.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "catalogue/catalogue.h"
#include "catalogue/labels.h"
#include "catalogue_worker_data.h"

using namespace lithoscan;
using namespace lithoscan::cat;
namespace data = lithoscan::test::worker;

namespace {

constexpr int kExitError = 1, kExitUsage = 2, kExitConflict = 3, kExitBusy = 4;

struct Args {
    std::vector<std::string> positional;
    OpenOptions open;
    int grid = data::kDefaultGrid;
    std::string value = "held";
    std::string goFile;
};

void say(const std::string& line) {
    std::cout << line << std::endl;  // endl flushes: the parent may kill us right after
}

[[noreturn]] void usage(const std::string& why) {
    std::cerr << "catalogue_worker: " << why << "\n"
              << "usage: catalogue_worker store-loop CAT INVENTORY COUNT | hold-lock CAT INVENTORY SECONDS |\n"
                 "       edit CAT INVENTORY FIELD VALUE BASED_ON | read-version CAT INVENTORY | create CAT INVENTORY\n"
                 "       [--busy-timeout MS] [--user NAME] [--grid N] [--value V] [--go-file PATH]\n";
    std::exit(kExitUsage);
}

int number(const std::string& text, const char* what) {
    try {
        std::size_t used = 0;
        const int n = std::stoi(text, &used);
        if (used == text.size()) return n;
    } catch (const std::exception&) {
        // reported below
    }
    usage(std::string(what) + " is not a number: " + text);
}

Args parse(int argc, char** argv) {
    Args a;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        const auto next = [&]() -> std::string {
            if (i + 1 >= argc) usage(arg + " needs a value");
            return argv[++i];
        };
        if (arg == "--busy-timeout") a.open.busyTimeoutMs = number(next(), "--busy-timeout");
        else if (arg == "--user") a.open.user = next();
        else if (arg == "--grid") a.grid = number(next(), "--grid");
        else if (arg == "--value") a.value = next();
        else if (arg == "--go-file") a.goFile = next();
        else if (arg.rfind("--", 0) == 0) usage("unknown option " + arg);
        else a.positional.push_back(arg);
    }
    if (a.positional.empty()) usage("no command");
    return a;
}

void needArgs(const Args& a, std::size_t n) {
    if (a.positional.size() != n) usage(a.positional[0] + " takes " + std::to_string(n - 1) + " arguments");
}

int storeLoop(const Args& a) {
    needArgs(a, 4);
    const int count = number(a.positional[3], "COUNT");
    Catalogue catalogue = Catalogue::open(a.positional[1], a.open);
    const std::int64_t id = catalogue.artifact(a.positional[2]).id;
    const int start = static_cast<int>(catalogue.meshVersions(id).size());
    TriMesh mesh = data::gridMesh(a.grid);
    AnnotationSet set;
    set.name = data::kAnnotationSet;
    say("start " + std::to_string(start));
    for (int i = 1; i <= count; ++i) {
        const int save = start + i;
        data::makeSave(mesh, save);
        set.faceLabels = data::annotationLabels(mesh.n_faces(), save);
        set.legend = defaultLegend(set.faceLabels);
        say("saving " + std::to_string(save));
        // The notes first and the big mesh next: were the three parts not one transaction, a
        // kill during most of a save would leave notes and meshes of different saves.
        catalogue.transaction([&] {
            catalogue.editArtifact(id, {{"notes", data::notesOf(save)}});
            catalogue.storeMesh(id, mesh, "test:save " + std::to_string(save));
            catalogue.saveAnnotations(id, set, data::notesOf(save));
        });
        say("committed " + std::to_string(save));
    }
    return 0;
}

int holdLock(const Args& a) {
    needArgs(a, 4);
    const int seconds = number(a.positional[3], "SECONDS");
    Catalogue catalogue = Catalogue::open(a.positional[1], a.open);
    const std::int64_t id = catalogue.artifact(a.positional[2]).id;
    catalogue.transaction([&] {
        catalogue.editArtifact(id, {{"notes", a.value}});
        say("locked");
        std::this_thread::sleep_for(std::chrono::seconds(seconds));
        say("committing");
    });
    say("released");
    return 0;
}

int edit(const Args& a) {
    needArgs(a, 6);
    const std::int64_t basedOn = number(a.positional[5], "BASED_ON_ROW_VERSION");
    Catalogue catalogue = Catalogue::open(a.positional[1], a.open);
    const std::int64_t id = catalogue.artifact(a.positional[2]).id;
    if (!a.goFile.empty()) {
        say("ready");
        while (!std::filesystem::exists(a.goFile)) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    try {
        say("ok " + std::to_string(catalogue.editArtifact(id, {{a.positional[3], a.positional[4]}}, basedOn)));
        return 0;
    } catch (const Conflict& e) {
        say(std::string("conflict: ") + e.what());
        return kExitConflict;
    } catch (const Busy& e) {
        say(std::string("busy: ") + e.what());
        return kExitBusy;
    }
}

int readVersion(const Args& a) {
    needArgs(a, 3);
    Catalogue catalogue = Catalogue::open(a.positional[1], a.open);
    say("version " + std::to_string(catalogue.artifact(a.positional[2]).rowVersion));
    return 0;
}

int create(const Args& a) {
    needArgs(a, 3);
    Catalogue catalogue = Catalogue::create(a.positional[1], a.open);
    ArtifactMetadata meta;
    meta.inventory = a.positional[2];
    meta.notes = data::notesOf(0);
    say("created " + std::to_string(catalogue.addArtifact(meta)));
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    const Args a = parse(argc, argv);
    const std::string& command = a.positional[0];
    try {
        if (command == "store-loop") return storeLoop(a);
        if (command == "hold-lock") return holdLock(a);
        if (command == "edit") return edit(a);
        if (command == "read-version") return readVersion(a);
        if (command == "create") return create(a);
    } catch (const Busy& e) {
        say(std::string("busy: ") + e.what());
        return kExitBusy;
    } catch (const Conflict& e) {
        say(std::string("conflict: ") + e.what());
        return kExitConflict;
    } catch (const Error& e) {
        say(std::string("error: ") + e.what());
        return kExitError;
    }
    usage("unknown command " + command);
}
