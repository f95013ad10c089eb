// The byte accounting below follows OpenMesh 9's OMReader.cc chunk by chunk (read_binary and
// read_binary_*_chunk): what it reads for each entity and type, and what it skips.
#include "io/om_check.h"

#include <string>
#include <vector>

#include <OpenMesh/Core/IO/OMFormat.hh>
#include <OpenMesh/Core/IO/writer/OMWriter.hh>

#include "base/error.h"
#include "io/byte_order.h"

namespace lithoscan::io {
namespace {

namespace om = OpenMesh::IO::OMFormat;
using Chunk = om::Chunk;

class OmWalker {
public:
    OmWalker(std::string_view bytes, const std::filesystem::path& path) : bytes_(bytes), path_(path) {}

    void walk() {
        readHeader();
        while (at_ < bytes_.size()) {
            const std::size_t chunkStart = at_;
            if (bytes_.size() - at_ < 2) fail(at_, "a cut-off chunk header at the end of the file");
            Chunk::Header chunk;
            chunk << loadScalar<std::uint16_t>(bytes_.data() + at_, swap_);
            at_ += 2;
            if (chunk.name_) name_ = readName("property name");
            else name_.clear();
            switch (chunk.entity_) {
                case Chunk::Entity_Vertex: vertexChunk(chunk, chunkStart); break;
                case Chunk::Entity_Face: faceChunk(chunk, chunkStart); break;
                case Chunk::Entity_Edge: edgeChunk(chunk, chunkStart, false); break;
                case Chunk::Entity_Halfedge: edgeChunk(chunk, chunkStart, true); break;
                case Chunk::Entity_Mesh:
                    if (chunk.type_ == Chunk::Type_Custom) custom(chunkStart);
                    else skip(om::chunk_data_size(header_, chunk), chunkStart);
                    break;
                case Chunk::Entity_Sentinel: finishAtSentinel(); return;
                default: fail(chunkStart, "a chunk of unknown entity " + std::to_string(chunk.entity_));
            }
        }
        // OpenMesh's writer always ends with the sentinel; without it the file was cut at a
        // chunk boundary and data (labels, say) would silently be missing.
        fail(bytes_.size(), "the file ends without the end-of-mesh chunk (is it cut off?)");
    }

private:
    [[noreturn]] void fail(std::size_t offset, const std::string& message) const {
        throw IoError(path_, FileLocation::atByte(offset), message);
    }

    void need(std::uint64_t n, std::size_t chunkStart, const char* what) const {
        if (n > bytes_.size() - at_) {
            fail(chunkStart, std::string("the ") + what + " chunk needs " + std::to_string(n) + " bytes after byte " +
                                 std::to_string(at_) + ", but the file ends at byte " + std::to_string(bytes_.size()));
        }
    }

    void readHeader() {
        if (bytes_.size() < 16) fail(bytes_.size(), "the file is too short for an OM header (16 bytes)");
        if (bytes_[0] != 'O' || bytes_[1] != 'M') fail(0, "expected the OM magic 'OM' at the start of the file");
        header_.magic_[0] = 'O';
        header_.magic_[1] = 'M';
        header_.mesh_ = static_cast<om::uchar>(bytes_[2]);
        header_.version_ = static_cast<om::uint8>(bytes_[3]);
        if (header_.mesh_ != 'T' && header_.mesh_ != 'Q' && header_.mesh_ != 'P') {
            fail(2, "unknown OM mesh type (expected T, Q or P)");
        }
        const auto version = header_.version_;
        const std::string text = std::to_string(om::major_version(version)) + "." + std::to_string(om::minor_version(version));
        if (version > OpenMesh::IO::_OMWriter_::get_version()) fail(3, "OM format " + text + " is newer than this OpenMesh reads");
        if (version < om::mk_version(2, 0)) {
            fail(3, "OM format " + text + " (written before OpenMesh 7) is not supported; re-save it with a current OpenMesh");
        }
        header_.n_vertices_ = loadScalar<std::uint32_t>(bytes_.data() + 4, swap_);
        header_.n_faces_ = loadScalar<std::uint32_t>(bytes_.data() + 8, swap_);
        header_.n_edges_ = loadScalar<std::uint32_t>(bytes_.data() + 12, swap_);
        // Positions take 12 bytes per vertex, a face's half-edge at least one, an edge's
        // connectivity at least six: counts beyond that are damage, refused before allocating.
        const std::uint64_t size = bytes_.size();
        if (header_.n_vertices_ > size / 12 || header_.n_faces_ > size || header_.n_edges_ > size / 6) {
            fail(4, "the header's counts (" + std::to_string(header_.n_vertices_) + " vertices, " +
                        std::to_string(header_.n_faces_) + " faces, " + std::to_string(header_.n_edges_) +
                        " edges) cannot fit in a file of " + std::to_string(size) + " bytes");
        }
        at_ = 16;
    }

    std::string readName(const char* what) {
        if (at_ >= bytes_.size()) fail(at_, std::string("the file ends before a ") + what);
        const std::size_t n = static_cast<unsigned char>(bytes_[at_]);
        if (n > bytes_.size() - at_ - 1) fail(at_, std::string("the file ends inside a ") + what);
        std::string name(bytes_.substr(at_ + 1, n));
        at_ += 1 + n;
        return name;
    }

    void skip(std::uint64_t n, std::size_t chunkStart) {
        need(n, chunkStart, "skipped");
        at_ += n;
    }

    // Vertex, face and half-edge data is stored into existing elements, so its chunk must come
    // after the chunk that creates them.
    void requireElements(bool created, std::uint32_t count, std::size_t chunkStart, const char* elements) const {
        if (!created && count > 0) fail(chunkStart, std::string("a chunk of ") + elements + " data before the " + elements + " exist");
    }

    void custom(std::size_t chunkStart) {
        if (header_.version_ > om::mk_version(2, 1)) (void)readName("property type name");
        need(4, chunkStart, "custom property");
        const std::uint32_t block = loadScalar<std::uint32_t>(bytes_.data() + at_, swap_);
        at_ += 4;
        need(block, chunkStart, "custom property");
        at_ += block;
    }

    // Signed integers of the chunk's width, as OMFormatT_impl.hh restores them into an int.
    template <class Check>
    void integers(const Chunk::Header& chunk, std::uint64_t n, std::size_t chunkStart, const char* what, Check check) {
        const std::size_t width = std::size_t{1} << chunk.bits_;
        need(n * width, chunkStart, what);
        for (std::uint64_t i = 0; i < n; ++i, at_ += width) {
            const char* p = bytes_.data() + at_;
            std::int64_t v = 0;
            switch (width) {
                case 1: v = loadScalar<std::int8_t>(p, swap_); break;
                case 2: v = loadScalar<std::int16_t>(p, swap_); break;
                case 4: v = loadScalar<std::int32_t>(p, swap_); break;
                default: v = static_cast<std::int32_t>(loadScalar<std::int64_t>(p, swap_)); break;
            }
            check(i, v, at_);
        }
    }

    void inRange(std::int64_t v, std::int64_t lo, std::int64_t hiExclusive, std::size_t at, const char* what) const {
        if (v < lo || v >= hiExclusive) {
            fail(at, std::string(what) + " " + std::to_string(v) + " is out of range (" + std::to_string(lo) + " to " +
                         std::to_string(hiExclusive - 1) + ")");
        }
    }

    // OpenMesh is built with assertions on the dimensions of what it reads (OMReader.cc), and a
    // failed one aborts the program.
    void requireDimensions(const Chunk::Header& chunk, std::size_t dims, std::size_t chunkStart, const char* what) const {
        if (om::dimensions(chunk) != dims) {
            fail(chunkStart, std::string("a ") + what + " chunk of " + std::to_string(om::dimensions(chunk)) +
                                 " components, expected " + std::to_string(dims));
        }
    }

    // Normals and positions: float or double triples; anything else makes the reader stop.
    std::size_t tripleSize(const Chunk::Header& chunk, std::size_t chunkStart, const char* what) const {
        if (chunk.bits_ == om::bits(0.0f)) return 12;
        if (chunk.bits_ == om::bits(0.0)) return 24;
        fail(chunkStart, std::string("a ") + what + " chunk of neither float nor double values");
    }

    void vertexChunk(const Chunk::Header& chunk, std::size_t start) {
        const std::uint64_t n = header_.n_vertices_;
        const std::int64_t halfedges = 2 * std::int64_t{header_.n_edges_};
        if (chunk.type_ != Chunk::Type_Pos) requireElements(havePositions_, header_.n_vertices_, start, "vertex");
        switch (chunk.type_) {
            case Chunk::Type_Pos: case Chunk::Type_Normal: case Chunk::Type_Color:
                requireDimensions(chunk, 3, start, "vertex");
                break;
            case Chunk::Type_Texcoord: requireDimensions(chunk, 2, start, "texture coordinate"); break;
            case Chunk::Type_Status: requireDimensions(chunk, 1, start, "vertex status"); break;
            default: break;
        }
        switch (chunk.type_) {
            case Chunk::Type_Pos:
                if (havePositions_) fail(start, "a second vertex position chunk");
                need(n * tripleSize(chunk, start, "vertex position"), start, "vertex position");
                at_ += n * tripleSize(chunk, start, "vertex position");
                havePositions_ = true;
                break;
            case Chunk::Type_Normal: need(n * tripleSize(chunk, start, "vertex normal"), start, "vertex normal"); at_ += n * tripleSize(chunk, start, "vertex normal"); break;
            case Chunk::Type_Texcoord: need(n * 8, start, "texture coordinate"); at_ += n * 8; break;
            case Chunk::Type_Color: need(n * 3, start, "vertex colour"); at_ += n * 3; break;
            case Chunk::Type_Status: need(n * 4, start, "vertex status"); at_ += n * 4; break;
            case Chunk::Type_Custom: custom(start); break;
            case Chunk::Type_Topology:
                integers(chunk, n, start, "vertex connectivity", [&](std::uint64_t, std::int64_t v, std::size_t at) {
                    inRange(v, -1, halfedges, at, "the half-edge of a vertex");
                });
                break;
            default: skip(n * om::vector_size(chunk), start); break;
        }
    }

    void faceChunk(const Chunk::Header& chunk, std::size_t start) {
        const std::uint64_t n = header_.n_faces_;
        const std::int64_t halfedges = 2 * std::int64_t{header_.n_edges_};
        if (chunk.type_ != Chunk::Type_Topology) requireElements(haveFaces_, header_.n_faces_, start, "face");
        if (chunk.type_ == Chunk::Type_Normal || chunk.type_ == Chunk::Type_Color) requireDimensions(chunk, 3, start, "face");
        if (chunk.type_ == Chunk::Type_Status) requireDimensions(chunk, 1, start, "face status");
        switch (chunk.type_) {
            case Chunk::Type_Topology:
                if (haveFaces_) fail(start, "a second face connectivity chunk");
                integers(chunk, n, start, "face connectivity", [&](std::uint64_t, std::int64_t v, std::size_t at) {
                    inRange(v, 0, halfedges, at, "the half-edge of a face");
                });
                haveFaces_ = true;
                break;
            case Chunk::Type_Normal: need(n * tripleSize(chunk, start, "face normal"), start, "face normal"); at_ += n * tripleSize(chunk, start, "face normal"); break;
            case Chunk::Type_Color: need(n * 3, start, "face colour"); at_ += n * 3; break;
            case Chunk::Type_Status: need(n * 4, start, "face status"); at_ += n * 4; break;
            case Chunk::Type_Custom: custom(start); break;
            default: skip(om::chunk_data_size(header_, const_cast<Chunk::Header&>(chunk)), start); break;
        }
    }

    void edgeChunk(const Chunk::Header& chunk, std::size_t start, bool halfedge) {
        const std::uint64_t n = std::uint64_t{header_.n_edges_} * (halfedge ? 2 : 1);
        const std::int64_t halfedges = 2 * std::int64_t{header_.n_edges_};
        if (halfedge && chunk.type_ == Chunk::Type_Topology) {
            if (haveHalfedges_) fail(start, "a second half-edge connectivity chunk");
            requireElements(havePositions_, header_.n_vertices_, start, "vertex");
            const std::int64_t vertices = header_.n_vertices_, faces = header_.n_faces_;
            integers(chunk, std::uint64_t{header_.n_edges_} * 6, start, "half-edge connectivity",
                     [&](std::uint64_t i, std::int64_t v, std::size_t at) {
                         switch (i % 3) {  // next, to-vertex, face, for each of the edge's two half-edges
                             case 0: inRange(v, 0, halfedges, at, "the next half-edge"); break;
                             case 1: inRange(v, 0, vertices, at, "the vertex of a half-edge"); break;
                             default: inRange(v, -1, faces, at, "the face of a half-edge"); break;
                         }
                     });
            haveHalfedges_ = true;
            return;
        }
        requireElements(haveHalfedges_, header_.n_edges_, start, halfedge ? "half-edge" : "edge");
        if (chunk.type_ == Chunk::Type_Status) requireDimensions(chunk, 1, start, "status");
        switch (chunk.type_) {
            case Chunk::Type_Custom: custom(start); break;
            case Chunk::Type_Status: need(n * 4, start, "status"); at_ += n * 4; break;
            default: skip(om::chunk_data_size(header_, const_cast<Chunk::Header&>(chunk)), start); break;
        }
    }

    void checkComplete(std::size_t at) const {
        if (header_.n_vertices_ > 0 && !havePositions_) fail(at, "the file has no vertex positions");
        if (header_.n_faces_ > 0 && !haveFaces_) fail(at, "the file has no face connectivity");
        if (header_.n_edges_ > 0 && !haveHalfedges_) fail(at, "the file has no half-edge connectivity");
    }

    void finishAtSentinel() const {
        checkComplete(at_);
        for (std::size_t i = at_; i < bytes_.size(); ++i) {
            if (bytes_[i] != '\0' && bytes_[i] != '\n') {
                fail(at_, std::to_string(bytes_.size() - at_) + " bytes follow the end-of-mesh chunk");
            }
        }
    }

    std::string_view bytes_;
    const std::filesystem::path& path_;
    const bool swap_ = needsSwap(true);  // OM files are little endian (OMReader: swap on MSB hosts)
    om::Header header_{};
    std::size_t at_ = 0;
    std::string name_;
    bool havePositions_ = false, haveFaces_ = false, haveHalfedges_ = false;
};

}  // namespace

void checkOmStructure(std::string_view bytes, const std::filesystem::path& path) { OmWalker(bytes, path).walk(); }

void checkOmTopology(const TriMesh& mesh, const std::filesystem::path& path) {
    auto fail = [&](const std::string& message) { throw IoError(path, "inconsistent OM connectivity: " + message); };
    const std::size_t nh = mesh.n_halfedges();
    std::vector<std::uint8_t> predecessors(nh, 0);
    for (std::size_t i = 0; i < nh; ++i) {
        const TriMesh::HalfedgeHandle h(static_cast<int>(i));
        const TriMesh::HalfedgeHandle next = mesh.next_halfedge_handle(h);
        if (!next.is_valid() || static_cast<std::size_t>(next.idx()) >= nh) fail("half-edge " + std::to_string(i) + " has no valid next");
        if (++predecessors[next.idx()] > 1) fail("half-edge " + std::to_string(next.idx()) + " follows two half-edges");
        if (mesh.face_handle(next) != mesh.face_handle(h)) fail("half-edge " + std::to_string(i) + " and its next lie in different faces");
        if (mesh.from_vertex_handle(next) != mesh.to_vertex_handle(h)) fail("half-edge " + std::to_string(i) + " does not continue where it ends");
        if (mesh.from_vertex_handle(h) == mesh.to_vertex_handle(h)) fail("half-edge " + std::to_string(i) + " starts and ends at one vertex");
    }
    for (auto f : mesh.all_faces()) {
        const auto h = mesh.halfedge_handle(f);
        if (!h.is_valid() || mesh.face_handle(h) != f) fail("face " + std::to_string(f.idx()) + " names a half-edge of another face");
        const auto h3 = mesh.next_halfedge_handle(mesh.next_halfedge_handle(mesh.next_halfedge_handle(h)));
        if (h3 != h) fail("face " + std::to_string(f.idx()) + " is not a triangle (TriMesh holds triangles only)");
    }
    for (auto v : mesh.all_vertices()) {
        const auto h = mesh.halfedge_handle(v);
        if (h.is_valid() && mesh.from_vertex_handle(h) != v) fail("vertex " + std::to_string(v.idx()) + " names a half-edge that does not start at it");
    }
}

}  // namespace lithoscan::io
