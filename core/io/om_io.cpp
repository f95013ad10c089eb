// OpenMesh's OM format through OpenMesh's own reader and writer (OpenMesh::IO::read_mesh /
// write_mesh with an in-memory stream), which store every persistent property. The file is
// checked before OpenMesh reads it and the connectivity after (om_check.h), and the write goes
// through AtomicFileWriter like every other format. A TriMesh with no other persistent property
// is written and read by om_fast.h instead (the same bytes, ten times faster); OpenMesh's reader
// and writer remain for everything else.
//
// Labels: OpenMesh's OM writer skips properties whose name has ':' as its second character
// (OMWriter.cc: those are its own "v:points", "f:normals", ...). TriMesh's label is therefore
// named "label" and written as it is; should it ever be given such a reserved name, it would be
// mirrored under "label" and restored from it (kLabelNameReserved below).
#include <algorithm>
#include <cstring>
#include <exception>
#include <iostream>
#include <istream>
#include <mutex>
#include <optional>
#include <ostream>
#include <streambuf>
#include <string>
#include <string_view>
#include <utility>

#include <OpenMesh/Core/IO/MeshIO.hh>

#include "base/error.h"
#include "io/atomic_file.h"
#include "io/file_bytes.h"
#include "io/formats.h"
#include "io/om_bytes.h"
#include "io/om_check.h"
#include "io/om_fast.h"

namespace lithoscan::io {
namespace {

constexpr std::string_view kLabelName = TriMesh::kFaceLabelProperty;
// True while OpenMesh would refuse to write the label under TriMesh's own name.
constexpr bool kLabelNameReserved = kLabelName.size() >= 2 && kLabelName[1] == ':';
constexpr const char* kStoredLabelName = kLabelNameReserved ? "label" : TriMesh::kFaceLabelProperty;

// An input stream over the bytes already in memory (no copy into a stringstream).
class MemoryInput : public std::streambuf {
public:
    explicit MemoryInput(std::string_view bytes) {
        char* p = const_cast<char*>(bytes.data());  // read only: no put area is set
        setg(p, p, p + bytes.size());
    }

protected:
    pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode which) override {
        if (!(which & std::ios_base::in)) return pos_type(off_type(-1));
        const off_type base = dir == std::ios_base::beg ? 0 : dir == std::ios_base::cur ? gptr() - eback() : egptr() - eback();
        const off_type target = base + off;
        if (target < 0 || target > egptr() - eback()) return pos_type(off_type(-1));
        setg(eback(), eback() + target, egptr());
        return pos_type(target);
    }
    pos_type seekpos(pos_type pos, std::ios_base::openmode which) override {
        return seekoff(off_type(pos), std::ios_base::beg, which);
    }
    // OpenMesh reads value by value: a plain copy instead of the base class's loop.
    std::streamsize xsgetn(char* s, std::streamsize n) override {
        const std::streamsize count = std::min<std::streamsize>(n, egptr() - gptr());
        std::memcpy(s, gptr(), static_cast<std::size_t>(count));
        gbump(static_cast<int>(count));
        return count;
    }
};

// An output stream that appends to a string (OpenMesh writes value by value).
class StringOutput : public std::streambuf {
public:
    explicit StringOutput(std::string& out) : out_(out) {}

protected:
    std::streamsize xsputn(const char* s, std::streamsize n) override {
        out_.append(s, static_cast<std::size_t>(n));
        return n;
    }
    int_type overflow(int_type c) override {
        if (!traits_type::eq_int_type(c, traits_type::eof())) out_.push_back(traits_type::to_char_type(c));
        return traits_type::not_eof(c);
    }

private:
    std::string& out_;
};

// An output stream into an AtomicFileWriter. The stream machinery swallows exceptions from a
// streambuf, so a failed write is remembered and rethrown once OpenMesh returns.
class AtomicOutput : public std::streambuf {
public:
    explicit AtomicOutput(AtomicFileWriter& file) : file_(file) {}
    void rethrowFailure() const {
        if (failure_) std::rethrow_exception(failure_);
    }

protected:
    std::streamsize xsputn(const char* s, std::streamsize n) override {
        if (failure_) return 0;
        try {
            file_.write(s, static_cast<std::size_t>(n));
            return n;
        } catch (...) {
            failure_ = std::current_exception();
            return 0;
        }
    }
    int_type overflow(int_type c) override {
        if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
        const char ch = traits_type::to_char_type(c);
        return xsputn(&ch, 1) == 1 ? c : traits_type::eof();
    }

private:
    AtomicFileWriter& file_;
    std::exception_ptr failure_;
};

// OpenMesh's OM writer prints "#bytes written: N" straight to std::clog (OMWriter.cc) for every
// mesh, which would fill the user's console as the catalogue stores meshes. While it writes,
// std::clog has no buffer (its writes do nothing); writes are serialized so that the buffer
// comes back whatever the threads. Lithoscan itself never writes to std::clog.
class QuietClog {
public:
    QuietClog() : lock_(mutex()), saved_(std::clog.rdbuf(nullptr)) {}
    ~QuietClog() {
        std::clog.rdbuf(saved_);
        std::clog.clear();
    }
    QuietClog(const QuietClog&) = delete;
    QuietClog& operator=(const QuietClog&) = delete;

private:
    static std::mutex& mutex() {
        static std::mutex m;
        return m;
    }
    std::lock_guard<std::mutex> lock_;
    std::streambuf* saved_;
};

bool hasDeletedElements(const TriMesh& mesh) {
    for (auto v : mesh.all_vertices()) if (mesh.status(v).deleted()) return true;
    for (auto f : mesh.all_faces()) if (mesh.status(f).deleted()) return true;
    for (auto e : mesh.all_edges()) if (mesh.status(e).deleted()) return true;
    return false;
}

}  // namespace

TriMesh readOm(const std::filesystem::path& path) {
    const FileBytes bytes = readWholeFile(path);
    return readOmBytes(bytes.view(), path);
}

TriMesh readOmBytes(std::string_view bytes, const std::filesystem::path& path) {
    checkOmStructure(bytes, path);

    TriMesh mesh;
    if (const std::optional<OmFastRead> fast = readOmFast(bytes, mesh)) {
        checkOmTopology(mesh, path);
        if (!fast->faceNormals || !fast->vertexNormals) updateNormalsInParallel(mesh);
        return mesh;
    }
    OpenMesh::FPropHandleT<std::int32_t> stored;
    if (kLabelNameReserved) mesh.add_property(stored, kStoredLabelName);
    MemoryInput buffer(bytes);
    std::istream in(&buffer);
    OpenMesh::IO::Options options = OpenMesh::IO::Options::VertexNormal | OpenMesh::IO::Options::FaceNormal;
    if (!OpenMesh::IO::read_mesh(mesh, in, ".om", options)) {
        throw IoError(path, "OpenMesh could not read the OM data (see its message on the console)");
    }
    checkOmTopology(mesh, path);

    if (kLabelNameReserved) {
        // The reader of format 2.2 also adds a property of the stored name and type; ours is
        // the first of that name, which is the one it filled.
        for (auto f : mesh.faces()) mesh.setFaceLabel(f, mesh.property(stored, f));
        mesh.remove_property(stored);
        for (OpenMesh::FPropHandleT<std::int32_t> extra; mesh.get_property_handle(extra, kStoredLabelName);) {
            mesh.remove_property(extra);
        }
    }
    if (!options.check(OpenMesh::IO::Options::FaceNormal) || !options.check(OpenMesh::IO::Options::VertexNormal))
        updateNormalsInParallel(mesh);
    return mesh;
}

namespace {

// Writes the OM stream; false when OpenMesh refused. The caller checks its own stream.
bool writeOmStream(std::ostream& stream, const TriMesh& mesh, const WriteOptions& options) {
    // A copy is written when the mesh has deleted elements (the OM writer would store them as
    // live ones) or when the label must be mirrored under a writable name or hidden.
    const bool deleted = hasDeletedElements(mesh);
    std::optional<TriMesh> copy;
    if (deleted || (options.writeLabels == kLabelNameReserved)) {
        copy.emplace(mesh);
        if (deleted) copy->garbage_collection();
        if (options.writeLabels) {
            OpenMesh::FPropHandleT<std::int32_t> stored;
            copy->add_property(stored, kStoredLabelName);
            copy->property(stored).set_persistent(true);
            for (auto f : copy->faces()) copy->property(stored, f) = copy->faceLabel(f);
        } else {
            copy->property(copy->labelProperty()).set_persistent(false);
        }
    }
    const TriMesh& out = copy ? *copy : mesh;

    OpenMesh::IO::Options flags = OpenMesh::IO::Options::Binary;
    if (options.writeNormals) flags += OpenMesh::IO::Options::VertexNormal | OpenMesh::IO::Options::FaceNormal;
    bool ok = false;
    {
        const QuietClog quiet;
        ok = OpenMesh::IO::write_mesh(out, stream, ".om", flags);
    }
    stream.flush();
    return ok;
}

// The bytes from om_fast.h, or nullopt when OpenMesh's writer must write them.
std::optional<std::string> writeOmFastBytes(const TriMesh& mesh, const WriteOptions& options) {
    if (kLabelNameReserved) return std::nullopt;
    if (hasDeletedElements(mesh)) {
        TriMesh copy(mesh);
        copy.garbage_collection();
        return writeOmFast(copy, options.writeLabels, options.writeNormals);
    }
    return writeOmFast(mesh, options.writeLabels, options.writeNormals);
}

}  // namespace

void writeOm(const std::filesystem::path& path, const TriMesh& mesh, const WriteOptions& options) {
    AtomicFileWriter file(path, options.syncToDisk);
    if (const std::optional<std::string> fast = writeOmFastBytes(mesh, options)) {
        file.write(fast->data(), fast->size());
        file.commit();
        return;
    }
    AtomicOutput buffer(file);
    std::ostream stream(&buffer);
    const bool ok = writeOmStream(stream, mesh, options);
    buffer.rethrowFailure();
    if (!ok || !stream) throw IoError(path, "OpenMesh could not write the OM file");
    file.commit();
}

std::string writeOmBytes(const TriMesh& mesh, const WriteOptions& options) {
    if (std::optional<std::string> fast = writeOmFastBytes(mesh, options)) return std::move(*fast);
    std::string bytes;
    // About what OM 2.2 takes: positions and half-edge connectivity, labels, normals if asked.
    bytes.reserve(64 + mesh.n_vertices() * (16 + (options.writeNormals ? 12 : 0)) +
                  mesh.n_faces() * (4 + 4 + (options.writeNormals ? 12 : 0)) + mesh.n_halfedges() * 12);
    StringOutput buffer(bytes);
    std::ostream stream(&buffer);
    if (!writeOmStream(stream, mesh, options) || !stream) throw Error("OpenMesh could not write the mesh in OM format");
    return bytes;
}

}  // namespace lithoscan::io
