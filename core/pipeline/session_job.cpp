// The whole-session job (session_job.h).
#include "pipeline/session_job.h"

#include <fstream>
#include <iterator>
#include <optional>

#include "base/error.h"
#include "base/stopwatch.h"
#include "io/atomic_file.h"
#include "catalogue/catalogue.h"
#include "pipeline/artifact_output.h"
#include "processing/head_calibration.h"

namespace lithoscan::pipeline {

namespace {
void writeJsonFile(const std::filesystem::path& p, const nlohmann::json& j) {
    io::AtomicFileWriter f(p);
    f.write(j.dump(2) + "\n");
    f.commit();
}
}  // namespace

SessionBoard readSessionBoard(const std::filesystem::path& session) {
    SessionBoard b;
    b.points = proc::sessionBoardPoints(session, {}, &b.info, &b.storedCalibration);
    return b;
}

namespace {

void makeOutputFolder(const std::filesystem::path& out) {
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    if (ec) throw IoError(out, "cannot create the output folder: " + ec.message());
}

SessionProcessingResult processGrouped(const SessionProcessing& job, const SessionBoard& b, const proc::GroupingResult& groups,
                                       double tPoints, const Stopwatch& t0, const Progress& progress) {
    namespace fs = std::filesystem;
    writeJsonFile(job.out / "groups.json", groupingJson(groups));
    std::optional<CatalogueTarget> target;
    if (!job.catalogue.empty()) {
        // Made now if it is a new file, so that a wrong location fails before hours of work.
        if (!cat::Catalogue::isServerLocation(job.catalogue) && !fs::exists(job.catalogue)) cat::Catalogue::create(job.catalogue);
        else cat::Catalogue::open(job.catalogue);
        target.emplace();
        target->location = job.catalogue;
        target->inventoryPattern = job.inventoryPattern;
        target->inventories = job.inventories;
        target->collection = job.collection;
        target->grouping = job.grouping;
        target->pipeline = job.pipeline;
        target->session = job.session;
        target->device = b.info.hello.deviceId;
        target->firmware = b.info.hello.firmware;
        if (b.storedCalibration) {
            std::ifstream in(job.session / proc::kCalibrationFile);
            target->calibrationJson.assign(std::istreambuf_iterator<char>(in), {});
        }
    }

    SessionProcessingResult result;
    result.report = proc::processGroups(b.points, groups, job.pipeline, [&](proc::ArtifactOutput& a) {
        writeArtifact(job.out, a);
        if (target && a.record.ok) storeInCatalogue(*target, a);
        if (job.onArtifact) job.onArtifact(a);
    }, progress.sub(0.1, 1.0));
    const auto& rep = result.report;
    result.summary = {{"session", job.session.string()},
                      {"calibration", b.storedCalibration ? "calibration.json" : "factory"},
                      {"profiles", b.info.profiles},
                      {"complete", b.info.complete},
                      {"points", b.points.size()},
                      {"artifacts", rep.artifacts.size()},
                      {"failed", rep.failed},
                      {"seconds", {{"points", tPoints},
                                   {"grouping", groups.seconds},
                                   {"pipeline_wall", rep.wallSeconds},
                                   {"stages", stageSecondsJson(rep.seconds)},
                                   {"total", t0.seconds()}}}};
    writeJsonFile(job.out / "summary.json", result.summary);
    result.summary["grouping"] = groupingJson(groups);
    nlohmann::json arts = nlohmann::json::array();
    for (const auto& r : rep.artifacts) arts.push_back(artifactJson(r));
    result.summary["artifact_records"] = std::move(arts);
    return result;
}

}  // namespace

SessionProcessingResult processSession(const SessionProcessing& job, const Progress& progress) {
    makeOutputFolder(job.out);
    const Stopwatch t0;
    progress.report(0.0, "reading the session");
    const SessionBoard b = readSessionBoard(job.session);
    progress.throwIfCancelled();
    const double tPoints = t0.seconds();
    if (job.onPoints) job.onPoints(b.info, b.points, b.storedCalibration);

    progress.report(0.05, "grouping");
    const proc::GroupingResult groups = proc::groupArtifacts(b.points, job.grouping);
    progress.throwIfCancelled();
    if (job.onGroups) job.onGroups(groups);
    return processGrouped(job, b, groups, tPoints, t0, progress);
}

SessionProcessingResult processConfirmedGroups(const SessionProcessing& job, const SessionBoard& board,
                                               const proc::GroupingResult& groups, const Progress& progress) {
    makeOutputFolder(job.out);
    return processGrouped(job, board, groups, 0.0, Stopwatch{}, progress);
}

}  // namespace lithoscan::pipeline
