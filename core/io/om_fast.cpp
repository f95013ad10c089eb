// The byte layout follows OpenMesh 9's OMWriter.cc (write_binary, store_binary_custom_chunk) and
// OMReader.cc (read_binary_*_chunk, for format 2.2) chunk by chunk; tests/unit/io/test_om_fast.cpp
// compares both directions with OpenMesh's own writer and reader byte by byte and handle by handle.
#include "io/om_fast.h"

#include <bit>
#include <cstdint>
#include <cstring>
#include <vector>

#include <OpenMesh/Core/IO/OMFormat.hh>
#include <OpenMesh/Core/IO/writer/OMWriter.hh>

#include "io/byte_order.h"

namespace lithoscan::io {
namespace {

namespace om = OpenMesh::IO::OMFormat;
using Chunk = om::Chunk;
using HH = TriMesh::HalfedgeHandle;

static_assert(sizeof(TriMesh::Point) == 12 && sizeof(TriMesh::Normal) == 12, "float triples are stored as they lie in memory");
constexpr bool kLittleEndian = std::endian::native == std::endian::little;
constexpr std::size_t kHeaderSize = 16;

std::uint16_t encode(const Chunk::Header& header) {
    om::uint16 v = 0;
    v << header;
    return v;
}

// A chunk header as the writer fills it: the fields it names, nothing else.
std::uint16_t chunkHeader(Chunk::Entity entity, Chunk::Type type, bool isSigned, bool isFloat, Chunk::Dim dim, unsigned bits,
                          bool named = false) {
    Chunk::Header h;
    std::memset(&h, 0, sizeof h);
    h.name_ = named;
    h.entity_ = entity;
    h.type_ = type;
    h.signed_ = isSigned;
    h.float_ = isFloat;
    h.dim_ = dim;
    h.bits_ = bits & 0x3u;  // the writer stores the custom element size (4) in this 2-bit field
    return encode(h);
}

std::uint16_t floatTripleHeader(Chunk::Entity entity, Chunk::Type type) {
    const OpenMesh::Vec3f v;
    return chunkHeader(entity, type, om::is_signed(v[0]), om::is_float(v[0]), om::dim(v), om::bits(v[0]));
}

std::uint16_t topologyHeader(Chunk::Entity entity, Chunk::Dim dim, Chunk::Integer_Size bits) {
    // OMWriter.cc marks connectivity chunks signed and "float" (sic).
    return chunkHeader(entity, Chunk::Type_Topology, true, true, dim, bits);
}

// A cursor that writes into a buffer sized beforehand.
class Writer {
public:
    explicit Writer(char* p) : p_(p) {}
    char* at() const { return p_; }
    void u8(std::uint8_t v) { *p_++ = static_cast<char>(v); }
    void u16(std::uint16_t v) { put(v); }
    void u32(std::uint32_t v) { put(v); }
    void bytes(const void* data, std::size_t n) {
        if (n) std::memcpy(p_, data, n);
        p_ += n;
    }
    void name(const std::string& s) {
        u8(static_cast<std::uint8_t>(s.size()));
        bytes(s.data(), s.size());
    }
    template <class T>
    void put(T v) {
        std::memcpy(p_, &v, sizeof v);
        p_ += sizeof v;
    }

private:
    char* p_;
};

template <class I>
void writeHalfedges(Writer& w, const TriMesh& mesh) {
    const std::size_t nh = mesh.n_halfedges();
    for (std::size_t i = 0; i < nh; ++i) {
        const HH h(static_cast<int>(i));
        w.put(static_cast<I>(mesh.next_halfedge_handle(h).idx()));
        w.put(static_cast<I>(mesh.to_vertex_handle(h).idx()));
        w.put(static_cast<I>(mesh.face_handle(h).idx()));
    }
}

template <class I>
void writeVertexHalfedges(Writer& w, const TriMesh& mesh) {
    for (auto v : mesh.all_vertices()) w.put(static_cast<I>(mesh.halfedge_handle(v).idx()));
}

template <class I>
void writeFaceHalfedges(Writer& w, const TriMesh& mesh) {
    for (auto f : mesh.all_faces()) w.put(static_cast<I>(mesh.halfedge_handle(f).idx()));
}

// Calls f with a value of the integer type of that width.
template <class F>
void withWidth(Chunk::Integer_Size bits, F&& f) {
    switch (bits) {
        case Chunk::Integer_8: f(std::int8_t{}); break;
        case Chunk::Integer_16: f(std::int16_t{}); break;
        case Chunk::Integer_32: f(std::int32_t{}); break;
        default: f(std::int64_t{}); break;
    }
}

// True when the writer would store a property: named, not one of OpenMesh's own ("x:..."), persistent.
template <class Iterator>
bool anyWritten(Iterator begin, Iterator end, const OpenMesh::BaseProperty* except, const OpenMesh::BaseProperty** found) {
    for (auto it = begin; it != end; ++it) {
        const OpenMesh::BaseProperty* p = *it;
        if (!p || p->name().empty() || (p->name().size() > 1 && p->name()[1] == ':') || !p->persistent()) continue;
        if (p == except) {
            if (found) *found = p;
            continue;
        }
        return true;
    }
    return false;
}

}  // namespace

std::optional<std::string> writeOmFast(const TriMesh& mesh, bool labels, bool normals) {
    if (!kLittleEndian) return std::nullopt;
    const OpenMesh::BaseProperty* label = &mesh.property(mesh.labelProperty());
    const OpenMesh::BaseProperty* writtenLabel = nullptr;
    if (anyWritten(mesh.vprops_begin(), mesh.vprops_end(), nullptr, nullptr) ||
        anyWritten(mesh.fprops_begin(), mesh.fprops_end(), label, &writtenLabel) ||
        anyWritten(mesh.eprops_begin(), mesh.eprops_end(), nullptr, nullptr) ||
        anyWritten(mesh.hprops_begin(), mesh.hprops_end(), nullptr, nullptr) ||
        anyWritten(mesh.mprops_begin(), mesh.mprops_end(), nullptr, nullptr)) {
        return std::nullopt;
    }
    if (!labels) writtenLabel = nullptr;
    if (writtenLabel && (writtenLabel->name().size() > Chunk::PropertyName::size_max ||
                         writtenLabel->get_storage_name().size() > Chunk::PropertyName::size_max))
        return std::nullopt;

    const std::size_t nv = mesh.n_vertices(), ne = mesh.n_edges(), nf = mesh.n_faces();
    const Chunk::Integer_Size bits = om::needed_bits(ne * 4);  // as OMWriter.cc: room for signed half-edge ids
    const std::size_t width = std::size_t{1} << bits;
    const bool faceNormals = normals && nf && mesh.has_face_normals();
    std::size_t size = kHeaderSize + 2 /* face connectivity */ + nf * width + 2 /* sentinel */;
    if (nv) size += 2 + nv * 12 + 2 + nv * width;
    if (nv && normals) size += 2 + nv * 12;
    if (ne) size += 2 + 6 * ne * width;
    if (faceNormals) size += 2 + nf * 12;
    const std::string storage = writtenLabel ? writtenLabel->get_storage_name() : std::string();
    if (writtenLabel) size += 2 + 1 + writtenLabel->name().size() + 1 + storage.size() + 4 + nf * 4;

    std::string out(size, '\0');
    Writer w(out.data());
    w.bytes("OMT", 3);
    w.u8(OpenMesh::IO::_OMWriter_::get_version());
    w.u32(static_cast<std::uint32_t>(nv));
    w.u32(static_cast<std::uint32_t>(nf));
    w.u32(static_cast<std::uint32_t>(ne));
    if (nv) {
        w.u16(floatTripleHeader(Chunk::Entity_Vertex, Chunk::Type_Pos));
        w.bytes(mesh.points(), nv * 12);
    }
    if (nv && normals) {
        w.u16(floatTripleHeader(Chunk::Entity_Vertex, Chunk::Type_Normal));
        w.bytes(mesh.property(mesh.vertex_normals_pph()).data_vector().data(), nv * 12);
    }
    withWidth(bits, [&](auto type) {
        using I = decltype(type);
        if (ne) {
            w.u16(topologyHeader(Chunk::Entity_Halfedge, Chunk::Dim_3D, bits));
            writeHalfedges<I>(w, mesh);
        }
        if (nv) {
            w.u16(topologyHeader(Chunk::Entity_Vertex, Chunk::Dim_1D, bits));
            writeVertexHalfedges<I>(w, mesh);
        }
        w.u16(topologyHeader(Chunk::Entity_Face, Chunk::Dim_1D, bits));
        writeFaceHalfedges<I>(w, mesh);
    });
    if (faceNormals) {
        w.u16(floatTripleHeader(Chunk::Entity_Face, Chunk::Type_Normal));
        w.bytes(mesh.property(mesh.face_normals_pph()).data_vector().data(), nf * 12);
    }
    if (writtenLabel) {
        w.u16(chunkHeader(Chunk::Entity_Face, Chunk::Type_Custom, false, false, Chunk::Dim_1D,
                          static_cast<unsigned>(writtenLabel->element_size()), true));
        w.name(writtenLabel->name());
        w.name(storage);
        w.u32(static_cast<std::uint32_t>(writtenLabel->size_of()));
        w.bytes(mesh.property(mesh.labelProperty()).data_vector().data(), nf * 4);
    }
    w.u16(chunkHeader(Chunk::Entity_Sentinel, Chunk::Type_Pos, false, false, Chunk::Dim_1D, 0));  // all other fields zero
    if (w.at() != out.data() + out.size()) return std::nullopt;  // unreachable: the sizes above are the writes below
    return out;
}

namespace {

// Where the chunks of writeOmFast's layout lie in a blob.
struct Layout {
    std::uint32_t nv = 0, nf = 0, ne = 0;
    const char* positions = nullptr;
    const char* vertexNormals = nullptr;
    const char* halfedges = nullptr;
    const char* vertexHalfedges = nullptr;
    const char* faceHalfedges = nullptr;
    const char* faceNormals = nullptr;
    const char* labels = nullptr;
    unsigned heWidth = 4, vWidth = 4, fWidth = 4;
};

class LayoutParser {
public:
    LayoutParser(std::string_view bytes, const TriMesh& mesh) : bytes_(bytes), mesh_(mesh) {}

    std::optional<Layout> parse() {
        if (bytes_.size() < kHeaderSize || bytes_.substr(0, 3) != "OMT" ||
            static_cast<std::uint8_t>(bytes_[3]) != om::mk_version(2, 2))
            return std::nullopt;
        Layout l;
        l.nv = loadScalar<std::uint32_t>(bytes_.data() + 4, false);
        l.nf = loadScalar<std::uint32_t>(bytes_.data() + 8, false);
        l.ne = loadScalar<std::uint32_t>(bytes_.data() + 12, false);
        at_ = kHeaderSize;
        Chunk::Header h{};
        if (!next(h)) return std::nullopt;
        if (l.nv) {
            if (!isFloatTriple(h, Chunk::Entity_Vertex, Chunk::Type_Pos) || !(l.positions = take(std::uint64_t{l.nv} * 12)) ||
                !next(h))
                return std::nullopt;
            if (isFloatTriple(h, Chunk::Entity_Vertex, Chunk::Type_Normal)) {
                if (!(l.vertexNormals = take(std::uint64_t{l.nv} * 12)) || !next(h)) return std::nullopt;
            }
        }
        if (l.ne) {
            if (!isTopology(h, Chunk::Entity_Halfedge, l.heWidth) || !(l.halfedges = take(std::uint64_t{l.ne} * 6 * l.heWidth)) ||
                !next(h))
                return std::nullopt;
        }
        if (l.nv) {
            if (!isTopology(h, Chunk::Entity_Vertex, l.vWidth) || !(l.vertexHalfedges = take(std::uint64_t{l.nv} * l.vWidth)) ||
                !next(h))
                return std::nullopt;
        }
        if (!isTopology(h, Chunk::Entity_Face, l.fWidth) || !(l.faceHalfedges = take(std::uint64_t{l.nf} * l.fWidth)) || !next(h))
            return std::nullopt;
        if (l.nf && isFloatTriple(h, Chunk::Entity_Face, Chunk::Type_Normal)) {
            if (!(l.faceNormals = take(std::uint64_t{l.nf} * 12)) || !next(h)) return std::nullopt;
        }
        if (h.entity_ == Chunk::Entity_Face && h.type_ == Chunk::Type_Custom && h.name_) {
            const OpenMesh::BaseProperty& label = mesh_.property(mesh_.labelProperty());
            if (name_ != label.name() || !readName(name_) || name_ != label.get_storage_name() || at_ + 4 > bytes_.size() ||
                loadScalar<std::uint32_t>(bytes_.data() + at_, false) != std::uint64_t{l.nf} * 4)
                return std::nullopt;
            at_ += 4;
            if (!(l.labels = take(std::uint64_t{l.nf} * 4)) || !next(h)) return std::nullopt;
        }
        if (h.entity_ != Chunk::Entity_Sentinel) return std::nullopt;
        return l;
    }

private:
    // The next chunk header, and its property name when it has one.
    bool next(Chunk::Header& h) {
        if (at_ + 2 > bytes_.size()) return false;
        h << loadScalar<std::uint16_t>(bytes_.data() + at_, false);
        at_ += 2;
        name_.clear();
        return !h.name_ || readName(name_);
    }
    bool readName(std::string& out) {
        if (at_ >= bytes_.size()) return false;
        const std::size_t n = static_cast<unsigned char>(bytes_[at_]);
        if (n > bytes_.size() - at_ - 1) return false;
        out.assign(bytes_.data() + at_ + 1, n);
        at_ += 1 + n;
        return true;
    }
    const char* take(std::uint64_t n) {
        if (n > bytes_.size() - at_) return nullptr;
        const char* p = bytes_.data() + at_;
        at_ += n;
        return p;
    }
    static bool isFloatTriple(const Chunk::Header& h, Chunk::Entity entity, Chunk::Type type) {
        return !h.name_ && h.entity_ == entity && h.type_ == type && h.float_ && h.dim_ == Chunk::Dim_3D &&
               h.bits_ == Chunk::Float_32;
    }
    // OMReader.cc reads connectivity as signed integers of the chunk's width, whatever its other fields.
    static bool isTopology(const Chunk::Header& h, Chunk::Entity entity, unsigned& width) {
        if (h.name_ || h.entity_ != entity || h.type_ != Chunk::Type_Topology) return false;
        width = 1u << h.bits_;
        return true;
    }

    std::string_view bytes_;
    const TriMesh& mesh_;
    std::size_t at_ = 0;
    std::string name_;
};

// A signed integer of `width` bytes, as OMFormatT_impl.hh restores it into an int.
inline int loadIndex(const char* p, unsigned width) {
    switch (width) {
        case 1: return loadScalar<std::int8_t>(p, false);
        case 2: return loadScalar<std::int16_t>(p, false);
        case 4: return loadScalar<std::int32_t>(p, false);
        default: return static_cast<int>(loadScalar<std::int64_t>(p, false));
    }
}

template <class T>
void copyInto(std::vector<T>& data, const char* from, std::size_t n) {
    if (n) std::memcpy(data.data(), from, n * sizeof(T));
}

}  // namespace

std::optional<OmFastRead> readOmFast(std::string_view bytes, TriMesh& mesh) {
    if (!kLittleEndian || mesh.n_vertices() || mesh.n_edges() || mesh.n_faces()) return std::nullopt;
    const std::optional<Layout> found = LayoutParser(bytes, mesh).parse();
    if (!found) return std::nullopt;
    const Layout& l = *found;

    // What OMReader.cc does element by element (add_vertex, add_edge, set_face, set_next,
    // add_face(halfedge), set_halfedge), done on arrays sized once.
    mesh.resize(l.nv, l.ne, l.nf);
    copyInto(mesh.property(mesh.points_pph()).data_vector(), l.positions, l.nv);
    if (l.vertexNormals) copyInto(mesh.property(mesh.vertex_normals_pph()).data_vector(), l.vertexNormals, l.nv);
    if (l.faceNormals) copyInto(mesh.property(mesh.face_normals_pph()).data_vector(), l.faceNormals, l.nf);
    if (l.labels) copyInto(mesh.property(mesh.labelProperty()).data_vector(), l.labels, l.nf);

    const unsigned w = l.heWidth;
    const std::size_t nh = std::size_t{l.ne} * 2;
    for (std::size_t i = 0; i < nh; ++i) {
        const char* p = l.halfedges + i * 3 * w;
        const HH h(static_cast<int>(i));
        mesh.set_vertex_handle(h, TriMesh::VertexHandle(loadIndex(p + w, w)));
        mesh.set_face_handle(h, TriMesh::FaceHandle(loadIndex(p + 2 * w, w)));
    }
    // Next (and with it prev) once every half-edge exists, in the reader's order.
    for (std::size_t i = 0; i < nh; ++i)
        mesh.set_next_halfedge_handle(HH(static_cast<int>(i)), HH(loadIndex(l.halfedges + i * 3 * w, w)));
    for (std::size_t i = 0; i < l.nv; ++i)
        mesh.set_halfedge_handle(TriMesh::VertexHandle(static_cast<int>(i)), HH(loadIndex(l.vertexHalfedges + i * l.vWidth, l.vWidth)));
    for (std::size_t i = 0; i < l.nf; ++i)
        mesh.set_halfedge_handle(TriMesh::FaceHandle(static_cast<int>(i)), HH(loadIndex(l.faceHalfedges + i * l.fWidth, l.fWidth)));
    return OmFastRead{l.vertexNormals != nullptr, l.faceNormals != nullptr};
}

}  // namespace lithoscan::io
