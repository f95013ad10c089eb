// The fast OM path (io/om_fast.h) against OpenMesh's own writer and reader: the same bytes out
// and the same mesh in, on meshes with boundaries, several components, isolated vertices, with
// and without labels and normals, at every index width the writer picks; other layouts are left
// to OpenMesh, and damaged blobs still give an IoError.
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include <OpenMesh/Core/IO/MeshIO.hh>

#include "io/om_bytes.h"
#include "io/om_fast.h"
#include "io_test_util.h"
#include "test_support.h"

namespace lithoscan::test {
namespace {

using io::readOmFast;
using io::writeOmFast;

// What OpenMesh itself writes for the mesh (Binary, and normals when asked).
std::string openMeshBytes(const TriMesh& mesh, bool normals) {
    std::ostringstream out(std::ios::binary);
    OpenMesh::IO::Options flags = OpenMesh::IO::Options::Binary;
    if (normals) flags += OpenMesh::IO::Options::VertexNormal | OpenMesh::IO::Options::FaceNormal;
    std::streambuf* clog = std::clog.rdbuf(nullptr);  // its "#bytes written" line
    const bool ok = OpenMesh::IO::write_mesh(mesh, out, ".om", flags);
    std::clog.rdbuf(clog);
    std::clog.clear();
    EXPECT_TRUE(ok);
    return out.str();
}

// What OpenMesh itself reads from the bytes.
TriMesh openMeshRead(const std::string& bytes) {
    TriMesh mesh;
    std::istringstream in(bytes, std::ios::binary);
    OpenMesh::IO::Options options = OpenMesh::IO::Options::VertexNormal | OpenMesh::IO::Options::FaceNormal;
    EXPECT_TRUE(OpenMesh::IO::read_mesh(mesh, in, ".om", options));
    return mesh;
}

// A grid of n x n vertices (a boundary), its faces labelled in bands.
TriMesh grid(int n, float dx = 0.f) {
    TriMesh mesh = toTriMesh(sampleMesh(n, false));
    for (auto v : mesh.vertices()) mesh.point(v)[0] += dx;
    return mesh;
}

TriMesh oneTriangle() {
    IndexedMesh m;
    m.vertices.addPoint({0.f, 0.f, 0.f});
    m.vertices.addPoint({1.f, 0.f, 0.f});
    m.vertices.addPoint({0.f, 1.f, 0.f});
    m.triangles.push_back({0, 1, 2});
    m.faceLabels = {5};
    return toTriMesh(m);
}

// Two grids side by side and three vertices on no face.
TriMesh componentsAndIsolatedVertices() {
    TriMesh mesh = grid(5);
    const TriMesh other = grid(4, 10.f);
    std::vector<TriMesh::VertexHandle> map;
    for (auto v : other.vertices()) map.push_back(mesh.add_vertex(other.point(v)));
    for (auto f : other.faces()) {
        std::vector<TriMesh::VertexHandle> fv;
        for (auto v : other.fv_range(f)) fv.push_back(map[static_cast<std::size_t>(v.idx())]);
        const auto nf = mesh.add_face(fv);
        mesh.setFaceLabel(nf, 40 + other.faceLabel(f));
    }
    for (int i = 0; i < 3; ++i) mesh.add_vertex(TriMesh::Point(-5.f, static_cast<float>(i), 1.f));
    mesh.update_normals();
    return mesh;
}

// A closed surface: no boundary half-edges at all.
TriMesh tetrahedron() {
    TriMesh mesh;
    const TriMesh::VertexHandle v[] = {mesh.add_vertex({0, 0, 0}), mesh.add_vertex({1, 0, 0}), mesh.add_vertex({0, 1, 0}),
                                       mesh.add_vertex({0, 0, 1})};
    const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
    for (const auto& f : faces) mesh.setFaceLabel(mesh.add_face(v[f[0]], v[f[1]], v[f[2]]), f[1] * 3 - 4);
    mesh.update_normals();
    return mesh;
}

// "same" or where the two byte strings first differ.
std::string difference(const std::string& a, const std::string& b) {
    if (a == b) return "same";
    std::size_t i = 0;
    while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
    auto at = [&](const std::string& s) {
        return i < s.size() ? std::to_string(static_cast<unsigned char>(s[i])) : std::string("end");
    };
    return "sizes " + std::to_string(a.size()) + " and " + std::to_string(b.size()) + ", first difference at byte " +
           std::to_string(i) + ": " + at(a) + " vs " + at(b);
}

struct Case {
    const char* name;
    TriMesh mesh;
};

std::vector<Case> cases() {
    std::vector<Case> out;
    out.push_back({"one triangle (8-bit indices)", oneTriangle()});
    out.push_back({"tetrahedron (closed)", tetrahedron()});
    out.push_back({"grid 8x8 (16-bit indices)", grid(8)});
    out.push_back({"two components and isolated vertices", componentsAndIsolatedVertices()});
    out.push_back({"grid 120x120 (32-bit indices)", grid(120)});
    out.push_back({"empty", TriMesh()});
    return out;
}

void expectSameMesh(const TriMesh& a, const TriMesh& b, bool normals, const char* what) {
    ASSERT_EQ(a.n_vertices(), b.n_vertices()) << what;
    ASSERT_EQ(a.n_edges(), b.n_edges()) << what;
    ASSERT_EQ(a.n_faces(), b.n_faces()) << what;
    for (auto v : a.all_vertices()) {
        ASSERT_EQ(a.point(v), b.point(v)) << what << " vertex " << v.idx();
        ASSERT_EQ(a.halfedge_handle(v), b.halfedge_handle(v)) << what << " vertex " << v.idx();
        ASSERT_EQ(a.status(v).bits(), b.status(v).bits()) << what;
        if (normals) {
            ASSERT_EQ(a.normal(v), b.normal(v)) << what << " vertex " << v.idx();
        }
    }
    for (auto h : a.all_halfedges()) {
        ASSERT_EQ(a.next_halfedge_handle(h), b.next_halfedge_handle(h)) << what << " half-edge " << h.idx();
        ASSERT_EQ(a.prev_halfedge_handle(h), b.prev_halfedge_handle(h)) << what << " half-edge " << h.idx();
        ASSERT_EQ(a.to_vertex_handle(h), b.to_vertex_handle(h)) << what << " half-edge " << h.idx();
        ASSERT_EQ(a.face_handle(h), b.face_handle(h)) << what << " half-edge " << h.idx();
    }
    for (auto e : a.all_edges()) ASSERT_EQ(a.status(e).bits(), b.status(e).bits()) << what;
    for (auto f : a.all_faces()) {
        ASSERT_EQ(a.halfedge_handle(f), b.halfedge_handle(f)) << what << " face " << f.idx();
        ASSERT_EQ(a.faceLabel(f), b.faceLabel(f)) << what << " face " << f.idx();
        ASSERT_EQ(a.status(f).bits(), b.status(f).bits()) << what;
        if (normals) {
            ASSERT_EQ(a.normal(f), b.normal(f)) << what << " face " << f.idx();
        }
    }
}

TEST(OmFast, WritesTheBytesOpenMeshWrites) {
    for (const Case& c : cases()) {
        for (bool normals : {false, true}) {
            const std::optional<std::string> fast = writeOmFast(c.mesh, true, normals);
            ASSERT_TRUE(fast) << c.name;
            EXPECT_EQ(difference(*fast, openMeshBytes(c.mesh, normals)), "same") << c.name << (normals ? " with normals" : "");
        }
    }
}

TEST(OmFast, WithoutLabelsWritesWhatOpenMeshWritesForANonPersistentLabel) {
    for (const Case& c : cases()) {
        TriMesh copy = c.mesh;
        copy.property(copy.labelProperty()).set_persistent(false);
        const std::optional<std::string> fast = writeOmFast(c.mesh, false, false);
        ASSERT_TRUE(fast) << c.name;
        EXPECT_EQ(difference(*fast, openMeshBytes(copy, false)), "same") << c.name;
    }
}

TEST(OmFast, ReadsTheMeshOpenMeshReads) {
    for (const Case& c : cases()) {
        for (bool normals : {false, true}) {
            for (bool labels : {false, true}) {
                TriMesh source = c.mesh;
                if (!labels) source.property(source.labelProperty()).set_persistent(false);
                const std::string bytes = openMeshBytes(source, normals);
                TriMesh fast;
                const std::optional<io::OmFastRead> read = readOmFast(bytes, fast);
                ASSERT_TRUE(read) << c.name;
                EXPECT_EQ(read->vertexNormals, normals && c.mesh.n_vertices() > 0) << c.name;
                EXPECT_EQ(read->faceNormals, normals && c.mesh.n_faces() > 0) << c.name;
                expectSameMesh(fast, openMeshRead(bytes), normals, c.name);
            }
        }
    }
}

WriteOptions withoutNormals() {
    WriteOptions o;
    o.writeNormals = false;  // as the catalogue stores meshes
    return o;
}

TEST(OmFast, ReadingThroughOmBytesGivesTheWrittenMeshWithItsNormals) {
    for (const Case& c : cases()) {
        const TriMesh back = io::readOmBytes(io::writeOmBytes(c.mesh, withoutNormals()), c.name);
        // Normals are recomputed on loading, as OpenMesh's update_normals computes them.
        TriMesh expected = c.mesh;
        expected.update_normals();
        expectSameMesh(back, expected, true, c.name);
    }
}

TEST(OmFast, OtherLayoutsAreLeftToOpenMesh) {
    TriMesh mesh = grid(6);
    OpenMesh::VPropHandleT<float> quality;
    mesh.add_property(quality, "quality");
    mesh.property(quality).set_persistent(true);
    for (auto v : mesh.vertices()) mesh.property(quality, v) = static_cast<float>(v.idx()) * 0.5f;
    EXPECT_FALSE(writeOmFast(mesh, true, false));  // another persistent property
    const std::string withQuality = io::writeOmBytes(mesh, withoutNormals());
    EXPECT_EQ(difference(withQuality, openMeshBytes(mesh, false)), "same");
    TriMesh untouched;
    EXPECT_FALSE(readOmFast(withQuality, untouched));
    EXPECT_EQ(untouched.n_vertices(), 0u);
    const TriMesh back = io::readOmBytes(withQuality, "quality.om");  // OpenMesh's reader
    ASSERT_EQ(back.n_faces(), mesh.n_faces());
    for (auto f : mesh.faces()) ASSERT_EQ(back.faceLabel(f), mesh.faceLabel(f));

    // Status chunks: written by OpenMesh on request, read by OpenMesh.
    std::ostringstream out(std::ios::binary);
    std::streambuf* clog = std::clog.rdbuf(nullptr);
    OpenMesh::IO::write_mesh(grid(5), out, ".om", OpenMesh::IO::Options::Binary | OpenMesh::IO::Options::Status);
    std::clog.rdbuf(clog);
    std::clog.clear();
    TriMesh statusMesh;
    EXPECT_FALSE(readOmFast(out.str(), statusMesh));
    EXPECT_EQ(io::readOmBytes(out.str(), "status.om").n_faces(), grid(5).n_faces());
}

TEST(OmFast, DamageAtWideIndicesIsAnIoError) {
    const std::string bytes = io::writeOmBytes(grid(120), withoutNormals());  // 32-bit indices
    for (std::size_t cut = 0; cut < bytes.size(); cut += 997) {
        EXPECT_THROW((void)io::readOmBytes(std::string_view(bytes).substr(0, cut), "cut.om"), IoError) << "cut at " << cut;
    }
    std::mt19937 rng(99);
    int refused = 0;
    for (int trial = 0; trial < 300; ++trial) {
        std::string damaged = bytes;
        for (int k = 0; k < 1 + trial % 4; ++k) damaged[rng() % damaged.size()] = static_cast<char>(rng());
        try {
            const IndexedMesh m = toIndexedMesh(io::readOmBytes(damaged, "bad.om"));
            for (const Triangle& t : m.triangles) {
                for (std::uint32_t i : t) ASSERT_LT(i, m.vertices.size());
            }
        } catch (const IoError&) {
            ++refused;
        }
    }
    EXPECT_GT(refused, 0);  // positions and labels take damage silently; connectivity does not
}

}  // namespace
}  // namespace lithoscan::test
