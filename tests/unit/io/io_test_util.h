// Helpers of the core/io tests: sample data with every channel, file access, and checks of
// IoError details.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "base/error.h"
#include "io/mesh_io.h"

namespace lithoscan::test {

// An n x n grid on a wavy surface: coordinates that are not round decimals, unit normals,
// colours, intensities, head ids, and a label per triangle (two labelled regions and cortex).
inline IndexedMesh sampleMesh(int n = 8, bool channels = true) {
    IndexedMesh m;
    PointCloud& v = m.vertices;
    if (channels) {
        v.enableNormals();
        v.enableColors();
        v.enableIntensity();
        v.enableHeads();
    }
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            const float x = 0.37f * i - 1.1f, y = 0.53f * j + 0.01f;
            const float z = 0.2f * std::sin(1.3f * x) * std::cos(0.7f * y) + 1e-3f * static_cast<float>(i * j);
            v.addPoint({x, y, z});
            const std::size_t k = v.size() - 1;
            if (channels) {
                v.setNormal(k, Eigen::Vector3f(-0.1f * x, 0.2f * y, 1.f).normalized());
                v.colors()[k] = {static_cast<std::uint8_t>(30 * i), static_cast<std::uint8_t>(255 - 20 * j),
                                 static_cast<std::uint8_t>((i * 37 + j * 11) % 256)};
                v.intensity()[k] = 0.25f * static_cast<float>(i) + 0.001f * static_cast<float>(j);
                v.heads()[k] = headFromIndex((i + j) % 5);  // 4 gives Unknown
            }
        }
    }
    for (int i = 0; i + 1 < n; ++i) {
        for (int j = 0; j + 1 < n; ++j) {
            const auto a = static_cast<std::uint32_t>(i * n + j), b = a + 1, c = a + static_cast<std::uint32_t>(n), d = c + 1;
            m.triangles.push_back({a, c, d});
            m.triangles.push_back({a, d, b});
            const std::int32_t label = i < n / 3 ? 7 : (j < n / 2 ? kLabelNone : -1);
            m.faceLabels.push_back(label);
            m.faceLabels.push_back(label == 7 ? 12 : label);
        }
    }
    return m;
}

inline void writeFile(const std::filesystem::path& p, const std::string& content) {
    std::ofstream out(p, std::ios::binary);
    out << content;
}

inline std::string readFile(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// Runs f, which must throw IoError; returns it for inspection (a failed test otherwise).
inline IoError expectIoError(const std::function<void()>& f) {
    try {
        f();
    } catch (const IoError& e) {
        return e;
    } catch (const std::exception& e) {
        ADD_FAILURE() << "expected IoError, got another exception: " << e.what();
        return IoError("", "wrong exception");
    }
    ADD_FAILURE() << "expected IoError, nothing was thrown";
    return IoError("", "nothing thrown");
}

inline ::testing::AssertionResult mentions(const IoError& e, const std::string& text) {
    if (std::string(e.what()).find(text) != std::string::npos) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "'" << e.what() << "' does not mention '" << text << "'";
}

inline void expectSamePositions(const PointCloud& a, const PointCloud& b) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(a.position(i), b.position(i)) << "point " << i;
    }
}

inline void expectSameNormals(const PointCloud& a, const PointCloud& b) {
    ASSERT_TRUE(b.hasNormals());
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a.normal(i), b.normal(i)) << "normal " << i;
}

}  // namespace lithoscan::test
