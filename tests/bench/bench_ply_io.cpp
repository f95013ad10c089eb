// Binary PLY throughput of core/io against the anchor of 200 MB/s for ten million points
// with normals, and OpenMesh's PLY reader on the same file for comparison. Timings are printed,
// never checked: benchmarks are not tests.
//
// Reads are measured twice: from the page cache (the file was just written) and cold, after
// posix_fadvise(DONTNEED) evicted the file, which is what opening a scan from disk costs.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <random>
#include <string>

#include <fcntl.h>
#include <unistd.h>

#include <benchmark/benchmark.h>
#include <OpenMesh/Core/IO/MeshIO.hh>

#include "io/mesh_io.h"

namespace {

using namespace lithoscan;

constexpr std::size_t kPoints = 10'000'000;
constexpr double kAnchorMBps = 200.0;

struct Fixture {
    std::filesystem::path dir;
    std::filesystem::path file;
    PointCloud cloud;
    std::uint64_t fileBytes = 0;

    Fixture() {
        char pattern[] = "/tmp/lithoscan-bench-ply-XXXXXX";
        if (!::mkdtemp(pattern)) {
            std::perror("mkdtemp");
            std::exit(1);
        }
        dir = pattern;
        file = dir / "cloud.ply";
        // A scan-like cloud: points on a wavy board with unit normals.
        cloud.enableNormals();
        cloud.resize(kPoints);
        std::mt19937 rng(42);
        std::uniform_real_distribution<float> u(0.f, 1.f);
        for (std::size_t i = 0; i < kPoints; ++i) {
            const float x = 1050.f * u(rng), y = 550.f * u(rng);
            cloud.setPosition(i, {x, y, 5.f * std::sin(0.01f * x) + 0.05f * u(rng)});
            cloud.setNormal(i, Eigen::Vector3f(-0.05f * std::cos(0.01f * x), 0.f, 1.f).normalized());
        }
        WriteOptions o;
        o.syncToDisk = false;
        writePointCloud(file, cloud, o);
        fileBytes = std::filesystem::file_size(file);
    }
    ~Fixture() {
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
    }
};

Fixture& fixture() {
    static Fixture f;
    return f;
}

std::map<std::string, double>& results() {
    static std::map<std::string, double> r;
    return r;
}

void evictFromPageCache(const std::filesystem::path& p) {
    const int fd = ::open(p.c_str(), O_RDONLY);
    if (fd < 0) return;
    ::fdatasync(fd);
    ::posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED);
    ::close(fd);
}

void report(benchmark::State& state, const std::string& name, double seconds, std::uint64_t iterations) {
    const double mbps = static_cast<double>(fixture().fileBytes) * static_cast<double>(iterations) / seconds / 1e6;
    state.counters["MB/s"] = mbps;
    state.counters["ratio_to_200MBps"] = mbps / kAnchorMBps;
    state.SetBytesProcessed(static_cast<std::int64_t>(fixture().fileBytes * iterations));
    results()[name] = mbps;
}

void BM_PlyWrite(benchmark::State& state, bool sync) {
    Fixture& f = fixture();
    WriteOptions o;
    o.syncToDisk = sync;
    double seconds = 0;
    std::uint64_t n = 0;
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        writePointCloud(f.dir / "out.ply", f.cloud, o);
        seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ++n;
        state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    report(state, sync ? "ply write (fsync)" : "ply write", seconds, n);
}

void BM_PlyRead(benchmark::State& state, bool cold) {
    Fixture& f = fixture();
    double seconds = 0;
    std::uint64_t n = 0;
    for (auto _ : state) {
        if (cold) evictFromPageCache(f.file);
        const auto t0 = std::chrono::steady_clock::now();
        PointCloud c = readPointCloud(f.file);
        const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        benchmark::DoNotOptimize(c.xs().data());
        if (c.size() != kPoints || !c.hasNormals()) state.SkipWithError("wrong cloud read back");
        seconds += dt;
        ++n;
        state.SetIterationTime(dt);
    }
    report(state, cold ? "ply read (cold)" : "ply read", seconds, n);
}

void BM_OpenMeshPlyRead(benchmark::State& state) {
    Fixture& f = fixture();
    double seconds = 0;
    std::uint64_t n = 0;
    for (auto _ : state) {
        TriMesh mesh;
        OpenMesh::IO::Options opt = OpenMesh::IO::Options::VertexNormal;
        const auto t0 = std::chrono::steady_clock::now();
        const bool ok = OpenMesh::IO::read_mesh(mesh, f.file.string(), opt);
        const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (!ok || mesh.n_vertices() != kPoints) state.SkipWithError("OpenMesh did not read the cloud");
        seconds += dt;
        ++n;
        state.SetIterationTime(dt);
    }
    report(state, "OpenMesh ply read", seconds, n);
}

BENCHMARK_CAPTURE(BM_PlyWrite, page_cache, false)->UseManualTime()->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlyWrite, fsync, true)->UseManualTime()->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlyRead, page_cache, false)->UseManualTime()->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlyRead, cold, true)->UseManualTime()->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenMeshPlyRead)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    std::printf("binary PLY, %zu points with normals, %.1f MB\n", kPoints, static_cast<double>(fixture().fileBytes) / 1e6);
    benchmark::RunSpecifiedBenchmarks();
    for (const auto& [name, mbps] : results()) {
        std::printf("%s: %.0f MB/s (ratio %.2f to the %.0f MB/s target)\n", name.c_str(), mbps, mbps / kAnchorMBps, kAnchorMBps);
    }
    benchmark::Shutdown();
    return 0;
}
