// Reading PLY files written by other programs: every scalar type, both byte orders, ascii,
// properties and elements to skip (lists included), polygons, labels, and damaged files.
#include <bit>
#include <cstring>

#include <sys/resource.h>

#include <gtest/gtest.h>

#include "io_test_util.h"
#include "test_support.h"

namespace lithoscan::test {
namespace {

// Binary record bytes in either byte order.
class Bytes {
public:
    explicit Bytes(bool bigEndian) : big_(bigEndian) {}
    template <class T>
    Bytes& put(T v) {
        char b[sizeof(T)];
        std::memcpy(b, &v, sizeof(T));
        if (big_ == (std::endian::native == std::endian::little)) std::reverse(b, b + sizeof(T));
        s_.append(b, sizeof(T));
        return *this;
    }
    const std::string& str() const { return s_; }

private:
    bool big_;
    std::string s_;
};

// A file with an element before the vertices (with a list), doubles, colours, two skipped
// vertex properties, faces with a skipped list and a label, and an element after the faces.
std::string richBinaryPly(bool big) {
    std::string h = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\n"
                    "element material 1\nproperty list uchar float ambient\n"
                    "element vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
                    "property float confidence\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
                    "property short flags\n"
                    "element face 2\nproperty list uchar float texcoord\nproperty list ushort int vertex_indices\n"
                    "property int label\n"
                    "element edge 1\nproperty list int uint ends\nproperty uchar kind\n"
                    "end_header\n";
    Bytes b(big);
    b.put<std::uint8_t>(3).put(0.1f).put(0.2f).put(0.3f);
    const double xyz[4][3] = {{0.125, -2.5, 1e-3}, {1.0 / 3.0, 4.0, -0.0}, {1e5, 2e-7, 3.5}, {-7.0, 8.25, 9.0}};
    for (int i = 0; i < 4; ++i) {
        b.put(xyz[i][0]).put(xyz[i][1]).put(xyz[i][2]).put(0.5f);
        b.put<std::uint8_t>(static_cast<std::uint8_t>(10 * i)).put<std::uint8_t>(200).put<std::uint8_t>(255);
        b.put<std::int16_t>(-3);
    }
    b.put<std::uint8_t>(2).put(0.f).put(1.f).put<std::uint16_t>(3).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(2).put<std::int32_t>(42);
    b.put<std::uint8_t>(0).put<std::uint16_t>(3).put<std::int32_t>(2).put<std::int32_t>(3).put<std::int32_t>(0).put<std::int32_t>(-5);
    b.put<std::int32_t>(2).put<std::uint32_t>(0).put<std::uint32_t>(3).put<std::uint8_t>(1);
    return h + b.str();
}

void expectRichContent(const IndexedMesh& m) {
    ASSERT_EQ(m.vertices.size(), 4u);
    EXPECT_EQ(m.vertices.position(1), Eigen::Vector3f(static_cast<float>(1.0 / 3.0), 4.f, 0.f));
    EXPECT_EQ(m.vertices.position(2), Eigen::Vector3f(1e5f, 2e-7f, 3.5f));
    ASSERT_TRUE(m.vertices.hasColors());
    EXPECT_EQ(m.vertices.colors()[3], (Rgb{30, 200, 255}));
    EXPECT_FALSE(m.vertices.hasNormals());
    ASSERT_EQ(m.triangles.size(), 2u);
    EXPECT_EQ(m.triangles[0], (Triangle{0, 1, 2}));
    EXPECT_EQ(m.triangles[1], (Triangle{2, 3, 0}));
    ASSERT_EQ(m.faceLabels.size(), 2u);
    EXPECT_EQ(m.faceLabels[0], 42);
    EXPECT_EQ(m.faceLabels[1], -5);
}

TEST(PlyReader, ReadsLittleEndianAndSkipsWhatItDoesNotUse) {
    ScratchDir dir;
    writeFile(dir / "rich.ply", richBinaryPly(false));
    expectRichContent(readMesh(dir / "rich.ply"));
}

TEST(PlyReader, ReadsBigEndianToTheSameMesh) {
    ScratchDir dir;
    writeFile(dir / "rich.ply", richBinaryPly(true));
    expectRichContent(readMesh(dir / "rich.ply"));
}

TEST(PlyReader, FansPolygonsAndRepeatsTheirLabel) {
    ScratchDir dir;
    writeFile(dir / "poly.ply",
              "ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\nproperty float y\nproperty float z\n"
              "element face 2\nproperty list uchar int vertex_index\nproperty int label\nend_header\n"
              "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 1.5 0\n-0.5 0.5 0\n"
              "5 0 1 2 4 3 9\n\n3 0 3 5 -1\n");
    const IndexedMesh m = readMesh(dir / "poly.ply");
    ASSERT_EQ(m.triangles.size(), 4u);
    EXPECT_EQ(m.triangles[0], (Triangle{0, 1, 2}));
    EXPECT_EQ(m.triangles[1], (Triangle{0, 2, 4}));
    EXPECT_EQ(m.triangles[2], (Triangle{0, 4, 3}));
    EXPECT_EQ(m.triangles[3], (Triangle{0, 3, 5}));
    EXPECT_EQ(m.faceLabels, (std::vector<std::int32_t>{9, 9, 9, -1}));
}

TEST(PlyReader, ReadsNormalsIntensityAndHeadsAndFloatColours) {
    ScratchDir dir;
    writeFile(dir / "c.ply",
              "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
              "property float nx\nproperty float ny\nproperty float nz\nproperty float red\nproperty float green\n"
              "property float blue\nproperty float alpha\nproperty float intensity\nproperty uchar head\nend_header\n"
              "1 2 3 0 0 1 1.0 0.5 0 1 0.75 2\n4 5 6 0 1 0 0 0 0.2 1 12.5 255\n");
    const PointCloud c = readPointCloud(dir / "c.ply");
    ASSERT_EQ(c.size(), 2u);
    ASSERT_TRUE(c.hasNormals());
    EXPECT_EQ(c.normal(1), Eigen::Vector3f(0, 1, 0));
    EXPECT_EQ(c.colors()[0], (Rgb{255, 128, 0}));
    EXPECT_EQ(c.colors()[1], (Rgb{0, 0, 51}));
    ASSERT_TRUE(c.hasIntensity());
    EXPECT_FLOAT_EQ(c.intensity()[1], 12.5f);
    ASSERT_TRUE(c.hasHeads());
    EXPECT_EQ(c.head(0), Head::C);
    EXPECT_EQ(c.head(1), Head::Unknown);
}

TEST(PlyReader, AcceptsFacesBeforeVertices) {
    ScratchDir dir;
    writeFile(dir / "order.ply",
              "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
              "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
              "3 2 1 0\n0 0 0\n1 0 0\n0 1 0\n");
    const IndexedMesh m = readMesh(dir / "order.ply");
    ASSERT_EQ(m.triangles.size(), 1u);
    EXPECT_EQ(m.triangles[0], (Triangle{2, 1, 0}));
    EXPECT_EQ(m.vertices.size(), 3u);
}

TEST(PlyReader, SkipsListsInTheVertexAndOtherElementsAsciiAndBinary) {
    ScratchDir dir;
    writeFile(dir / "lists.ply",
              "ply\nformat ascii 1.0\nelement camera 2\nproperty list uchar float k\nproperty int id\n"
              "element vertex 3\nproperty float x\nproperty list uchar int neighbours\nproperty float y\nproperty float z\n"
              "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
              "3 1 2 3 7\n0 8\n"
              "1 2 1 2 2 3\n4 0 5 6\n7 3 0 1 2 8 9\n3 2 1 0\n");
    const IndexedMesh m = readMesh(dir / "lists.ply");
    ASSERT_EQ(m.vertices.size(), 3u);
    EXPECT_EQ(m.vertices.position(0), Eigen::Vector3f(1, 2, 3));
    EXPECT_EQ(m.vertices.position(1), Eigen::Vector3f(4, 5, 6));
    EXPECT_EQ(m.vertices.position(2), Eigen::Vector3f(7, 8, 9));
    EXPECT_EQ(m.triangles.at(0), (Triangle{2, 1, 0}));

    std::string h = "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\n"
                    "property list uchar int neighbours\nproperty float y\nproperty float z\nend_header\n";
    Bytes b(false);
    b.put(1.f).put<std::uint8_t>(2).put<std::int32_t>(5).put<std::int32_t>(6).put(2.f).put(3.f);
    b.put(4.f).put<std::uint8_t>(0).put(5.f).put(6.f);
    writeFile(dir / "lists_binary.ply", h + b.str());
    const PointCloud c = readPointCloud(dir / "lists_binary.ply");
    ASSERT_EQ(c.size(), 2u);
    EXPECT_EQ(c.position(0), Eigen::Vector3f(1, 2, 3));
    EXPECT_EQ(c.position(1), Eigen::Vector3f(4, 5, 6));
}

// Every integer type as list count and as index, in both byte orders.
class PlyIndexTypes : public ::testing::TestWithParam<std::tuple<const char*, const char*, bool>> {};

template <class T>
void putInt(Bytes& b, std::int64_t v) {
    b.put(static_cast<T>(v));
}

void putTyped(Bytes& b, const std::string& type, std::int64_t v) {
    if (type == "char") putInt<std::int8_t>(b, v);
    else if (type == "uchar") putInt<std::uint8_t>(b, v);
    else if (type == "short") putInt<std::int16_t>(b, v);
    else if (type == "ushort") putInt<std::uint16_t>(b, v);
    else if (type == "int") putInt<std::int32_t>(b, v);
    else putInt<std::uint32_t>(b, v);
}

TEST_P(PlyIndexTypes, ReadTheSameTriangles) {
    const auto [countType, indexType, big] = GetParam();
    std::string h = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 2\n"
                    "property list " + countType + " " + indexType + " vertex_indices\nend_header\n";
    Bytes b(big);
    for (int i = 0; i < 4; ++i) b.put(float(i)).put(float(i * i)).put(0.5f);
    putTyped(b, countType, 3);
    for (int v : {0, 1, 2}) putTyped(b, indexType, v);
    putTyped(b, countType, 3);
    for (int v : {3, 2, 1}) putTyped(b, indexType, v);
    ScratchDir dir;
    writeFile(dir / "t.ply", h + b.str());
    const IndexedMesh m = readMesh(dir / "t.ply");
    ASSERT_EQ(m.triangles.size(), 2u);
    EXPECT_EQ(m.triangles[1], (Triangle{3, 2, 1}));
    EXPECT_EQ(m.vertices.position(3), Eigen::Vector3f(3, 9, 0.5f));
}

INSTANTIATE_TEST_SUITE_P(AllIntegerTypes, PlyIndexTypes,
                         ::testing::Combine(::testing::Values("char", "uchar", "short", "ushort", "int", "uint"),
                                            ::testing::Values("char", "uchar", "short", "ushort", "int", "uint"),
                                            ::testing::Bool()));

// Vertex coordinates of every scalar type.
class PlyCoordinateTypes : public ::testing::TestWithParam<const char*> {};

TEST_P(PlyCoordinateTypes, ConvertToFloat) {
    const std::string type = GetParam();
    std::string h = "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty " + type + " x\nproperty " + type +
                    " y\nproperty " + type + " z\nend_header\n";
    Bytes b(false);
    auto put = [&](int v) {
        if (type == "float") b.put(static_cast<float>(v));
        else if (type == "double") b.put(static_cast<double>(v));
        else putTyped(b, type, v);
    };
    put(7);
    put(100);
    put(type == "uchar" || type == "ushort" || type == "uint" ? 3 : -3);
    ScratchDir dir;
    writeFile(dir / "c.ply", h + b.str());
    const PointCloud c = readPointCloud(dir / "c.ply");
    ASSERT_EQ(c.size(), 1u);
    EXPECT_EQ(c.position(0).x(), 7.f);
    EXPECT_EQ(c.position(0).y(), 100.f);
    EXPECT_EQ(std::abs(c.position(0).z()), 3.f);
}

INSTANTIATE_TEST_SUITE_P(AllScalarTypes, PlyCoordinateTypes,
                         ::testing::Values("char", "uchar", "short", "ushort", "int", "uint", "float", "double"));

TEST(PlyReader, MeshFileGivesItsVerticesAsPoints) {
    ScratchDir dir;
    writeFile(dir / "rich.ply", richBinaryPly(false));
    const PointCloud c = readPointCloud(dir / "rich.ply");
    EXPECT_EQ(c.size(), 4u);
    EXPECT_EQ(c.position(3), Eigen::Vector3f(-7.f, 8.25f, 9.f));
}

// ---- damaged files -------------------------------------------------------------------------

// Lowers the soft address-space limit for its lifetime.
class AddressSpaceCap {
public:
    explicit AddressSpaceCap(std::size_t bytes) {
#if !defined(__SANITIZE_ADDRESS__)
        if (::getrlimit(RLIMIT_AS, &old_) == 0 && (old_.rlim_cur == RLIM_INFINITY || old_.rlim_cur > bytes)) {
            struct rlimit lower = old_;
            lower.rlim_cur = bytes;
            active_ = ::setrlimit(RLIMIT_AS, &lower) == 0;
        }
#else
        (void)bytes;
#endif
    }
    ~AddressSpaceCap() {
        if (active_) ::setrlimit(RLIMIT_AS, &old_);
    }
    AddressSpaceCap(const AddressSpaceCap&) = delete;
    AddressSpaceCap& operator=(const AddressSpaceCap&) = delete;

private:
    struct rlimit old_ {};
    bool active_ = false;
};

const char* kBinaryHeader =
    "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\nproperty float y\n"
    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";

std::string binaryBody(int vertices, std::int32_t lastIndex = 2) {
    Bytes b(false);
    for (int i = 0; i < vertices; ++i) b.put(float(i)).put(0.f).put(1.f);
    b.put<std::uint8_t>(3).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(lastIndex);
    return b.str();
}

TEST(PlyReaderDamage, ShortBinaryVertexDataNamesTheByteAndTheCount) {
    ScratchDir dir;
    const std::string header = kBinaryHeader;
    writeFile(dir / "short.ply", header + binaryBody(100).substr(0, 1000));
    const IoError e = expectIoError([&] { (void)readMesh(dir / "short.ply"); });
    ASSERT_TRUE(e.where().byteOffset.has_value()) << e.what();
    EXPECT_EQ(*e.where().byteOffset, header.size() + 83 * 12);  // vertex 83 is the first incomplete one
    EXPECT_TRUE(mentions(e, "vertex 83 of 100"));
    EXPECT_TRUE(mentions(e, "100 'vertex' records of 12 bytes"));
    EXPECT_EQ(e.file(), dir / "short.ply");
}

TEST(PlyReaderDamage, CutInsideTheFacesIsAnErrorWithItsOffset) {
    ScratchDir dir;
    const std::string header = kBinaryHeader;
    const std::string body = binaryBody(100);
    writeFile(dir / "cut.ply", header + body.substr(0, body.size() - 2));
    const IoError e = expectIoError([&] { (void)readMesh(dir / "cut.ply"); });
    ASSERT_TRUE(e.where().byteOffset.has_value());
    EXPECT_EQ(*e.where().byteOffset, header.size() + 1200);
    EXPECT_TRUE(mentions(e, "face 0 of 1 is cut off"));
}

TEST(PlyReaderDamage, IndexOutOfRangeIsAnError) {
    ScratchDir dir;
    const std::string header = kBinaryHeader;
    writeFile(dir / "range.ply", header + binaryBody(100, 100));
    IoError e = expectIoError([&] { (void)readMesh(dir / "range.ply"); });
    EXPECT_TRUE(mentions(e, "face 0 refers to vertex 100, but there are 100 vertices"));
    EXPECT_EQ(*e.where().byteOffset, header.size() + 1200);
    writeFile(dir / "negative.ply", header + binaryBody(100, -1));
    e = expectIoError([&] { (void)readMesh(dir / "negative.ply"); });
    EXPECT_TRUE(mentions(e, "refers to vertex -1"));
}

TEST(PlyReaderDamage, AbsurdCountIsRefusedAtOnceWithoutAllocating) {
    ScratchDir dir;
    writeFile(dir / "huge.ply",
              "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\n"
              "property float z\nend_header\n" + std::string(64, '\0'));
    {
        // With the address space capped, allocating the 48 GB first would throw bad_alloc
        // instead of the IoError. (AddressSanitizer reserves terabytes, so it cannot be capped.)
        AddressSpaceCap cap(std::size_t{2} << 30);
        const IoError e = expectIoError([&] { (void)readPointCloud(dir / "huge.ply"); });
        EXPECT_TRUE(mentions(e, "only 64 bytes follow"));
    }
    writeFile(dir / "huge.ply", "ply\nformat ascii 1.0\nelement vertex 900000000000\nproperty float x\nproperty float y\n"
                                "property float z\nend_header\n0 0 0\n");
    EXPECT_TRUE(mentions(expectIoError([&] { (void)readPointCloud(dir / "huge.ply"); }), "more than the 4294967295"));
}

TEST(PlyReaderDamage, DataBeyondTheDeclaredCountsIsNotSilentlyDropped) {
    ScratchDir dir;
    const std::string header = kBinaryHeader;
    writeFile(dir / "long.ply", header + binaryBody(100) + binaryBody(3));
    const IoError e = expectIoError([&] { (void)readMesh(dir / "long.ply"); });
    EXPECT_TRUE(mentions(e, "counts too small"));
    EXPECT_EQ(*e.where().byteOffset, header.size() + 1213);
    // A trailing line break is harmless.
    writeFile(dir / "newline.ply", header + binaryBody(100) + "\n");
    EXPECT_EQ(readMesh(dir / "newline.ply").triangles.size(), 1u);
}

struct AsciiDamage {
    const char* body;
    std::uint64_t line;
    const char* says;
};
// Readable test names in ctest: the value printed is what the case checks.
inline void PrintTo(const AsciiDamage& c, std::ostream* os) { *os << c.says; }

class PlyAsciiDamage : public ::testing::TestWithParam<AsciiDamage> {};

TEST_P(PlyAsciiDamage, NamesTheLine) {
    const AsciiDamage& c = GetParam();
    ScratchDir dir;
    writeFile(dir / "a.ply",
              std::string("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                          "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                          "element face 1\nproperty list uchar int vertex_indices\nend_header\n") + c.body);
    const IoError e = expectIoError([&] { (void)readMesh(dir / "a.ply"); });
    ASSERT_TRUE(e.where().line.has_value()) << e.what();
    EXPECT_EQ(*e.where().line, c.line) << e.what();
    EXPECT_TRUE(mentions(e, c.says));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, PlyAsciiDamage,
    ::testing::Values(
        AsciiDamage{"0 0 0 1 2 3\n1 0 0 1 2\n0 1 0 1 2 3\n3 0 1 2\n", 14, "ends before its property 'blue'"},
        AsciiDamage{"0 0 0 1 2 3\n1 0 zero 1 2 3\n0 1 0 1 2 3\n3 0 1 2\n", 14, "expected a float for property 'z'"},
        AsciiDamage{"0 0 0 1 2 3\n1 0 0 1 2 3 4\n0 1 0 1 2 3\n3 0 1 2\n", 14, "more values"},
        AsciiDamage{"0 0 0 1 2 3\n1 0 0 1 256 3\n0 1 0 1 2 3\n3 0 1 2\n", 14, "outside the range of uchar"},
        AsciiDamage{"0 0 0 1 2 3\n1 0 0 1 2 3\n0 1 0 1 2 3\n3 0 1\n", 16, "promises 3 items"},
        AsciiDamage{"0 0 0 1 2 3\n1 0 0 1 2 3\n0 1 0 1 2 3\n3 0 1 3\n", 16, "refers to vertex 3"},
        AsciiDamage{"0 0 0 1 2 3\n1 0 0 1 2 3\n0 1 0 1 2 3\n2 0 1\n", 16, "has 2 vertices, expected at least 3"},
        AsciiDamage{"0 0 0 1 2 3\n1 0 0 1 2 3\n0 1 0 1 2 3\n", 16, "ends before face 0 of 1"},
        AsciiDamage{"0 0 0 1 2 3\n1 0 0 1 2 3\n0 1 0 1 2 3\n3 0 1 2\n3 0 1 2\n", 17, "counts in the header too small"}));

TEST(PlyReaderDamage, MissingCoordinatesOrFaceIndicesAreNamed) {
    ScratchDir dir;
    writeFile(dir / "nox.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float y\nproperty float z\nend_header\n1 2\n");
    IoError e = expectIoError([&] { (void)readMesh(dir / "nox.ply"); });
    EXPECT_TRUE(mentions(e, "lacks a scalar property 'x'"));
    EXPECT_EQ(*e.where().line, 3u);
    writeFile(dir / "noface.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                                  "property float z\nelement face 1\nproperty list uchar int corners\nend_header\n1 2 3\n3 0 0 0\n");
    e = expectIoError([&] { (void)readMesh(dir / "noface.ply"); });
    EXPECT_TRUE(mentions(e, "vertex_indices"));
    writeFile(dir / "novertex.ply", "ply\nformat ascii 1.0\nelement point 1\nproperty float x\nend_header\n1\n");
    EXPECT_TRUE(mentions(expectIoError([&] { (void)readMesh(dir / "novertex.ply"); }), "no 'vertex' element"));
}

TEST(PlyReaderDamage, MissingFileIsAnIoErrorNamingIt) {
    ScratchDir dir;
    const IoError e = expectIoError([&] { (void)readMesh(dir / "absent.ply"); });
    EXPECT_EQ(e.file(), dir / "absent.ply");
    EXPECT_TRUE(mentions(e, "No such file"));
    std::filesystem::create_directory(dir / "folder.ply");
    EXPECT_TRUE(mentions(expectIoError([&] { (void)readMesh(dir / "folder.ply"); }), "is a directory"));
}

}  // namespace
}  // namespace lithoscan::test
