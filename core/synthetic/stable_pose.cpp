#include "synthetic/stable_pose.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <numeric>
#include <string>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "base/error.h"

namespace lithoscan::synth {
namespace {

struct HullTriangle {
    std::array<int, 3> v;  // indices into the hull's point list, counter-clockwise from outside
    Eigen::Vector3d normal;
    double offset;
};

// The triangulated convex hull of the points (Qhull "Qt": merged coplanar facets come out as
// triangles that share one plane).
std::vector<HullTriangle> convexHull(const std::vector<double>& coords, std::vector<Eigen::Vector3d>& points) {
    const int n = static_cast<int>(coords.size() / 3);
    points.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) points[static_cast<std::size_t>(i)] = {coords[3 * i], coords[3 * i + 1], coords[3 * i + 2]};

    char* errorText = nullptr;
    std::size_t errorSize = 0;
    FILE* errors = open_memstream(&errorText, &errorSize);
    qhT qhData;
    qhT* qh = &qhData;
    qh_zero(qh, errors);
    std::vector<double> copy = coords;  // Qhull may reorder nothing, but takes a non-const pointer
    char command[] = "qhull Qt";
    const int status = qh_new_qhull(qh, 3, n, copy.data(), False, command, nullptr, errors);
    std::vector<HullTriangle> triangles;
    if (status == 0) {
        facetT* facet;
        FORALLfacets {
            HullTriangle t;
            int k = 0;
            vertexT *vertex, **vertexp;
            FOREACHvertex_(facet->vertices) {
                if (k < 3) t.v[static_cast<std::size_t>(k)] = qh_pointid(qh, vertex->point);
                ++k;
            }
            if (k != 3) continue;  // cannot happen with Qt, but a non-triangle is of no use here
            t.normal = {facet->normal[0], facet->normal[1], facet->normal[2]};
            t.offset = -facet->offset;  // Qhull's plane is n.x + offset = 0
            const Eigen::Vector3d& a = points[static_cast<std::size_t>(t.v[0])];
            const Eigen::Vector3d& b = points[static_cast<std::size_t>(t.v[1])];
            const Eigen::Vector3d& c = points[static_cast<std::size_t>(t.v[2])];
            if ((b - a).cross(c - a).dot(t.normal) < 0.0) std::swap(t.v[1], t.v[2]);
            triangles.push_back(t);
        }
    }
    qh_freeqhull(qh, !qh_ALL);
    int curlong = 0, totlong = 0;
    qh_memfreeshort(qh, &curlong, &totlong);
    std::fclose(errors);
    const std::string message = errorText ? std::string(errorText, errorSize) : std::string();
    std::free(errorText);
    if (status != 0) throw Error("resting poses: Qhull failed (" + std::to_string(status) + "): " + message);
    return triangles;
}

// Solid angle of triangle abc seen from the origin (Van Oosterom and Strackee, 1983).
double solidAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double numerator = a.dot(b.cross(c));
    const double denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    return std::abs(2.0 * std::atan2(numerator, denominator));
}

double pointSegmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const Eigen::Vector3d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    return (a + t * ab - p).norm();
}

int findRoot(std::vector<int>& parent, int x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
        parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
        x = parent[static_cast<std::size_t>(x)];
    }
    return x;
}

// A hull facet: coplanar triangles merged.
struct Facet {
    Eigen::Vector3d normal;
    double offset = 0;
    std::vector<int> triangles;
    struct Edge {
        int a, b;        // point indices
        int neighbour;   // facet across the edge
    };
    std::vector<Edge> boundary;
    bool stable = false;
    double margin = 0;  // signed: negative when the projection is outside
    double solidAngle = 0;
    int next = -1;      // facet it tips onto
};

}  // namespace

MassProperties massProperties(const IndexedMesh& mesh) {
    MassProperties m;
    double six = 0.0;
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    for (const Triangle& t : mesh.triangles) {
        const Eigen::Vector3d a = mesh.vertices.position(t[0]).cast<double>();
        const Eigen::Vector3d b = mesh.vertices.position(t[1]).cast<double>();
        const Eigen::Vector3d c = mesh.vertices.position(t[2]).cast<double>();
        const double v6 = a.dot(b.cross(c));  // six times the signed tetrahedron volume
        six += v6;
        moment += v6 * (a + b + c);  // tetrahedron centroid (0 + a + b + c) / 4, weighted
    }
    m.volume = six / 6.0;
    if (std::abs(six) > 0.0) m.centreOfMass = moment / (4.0 * six);
    return m;
}

std::vector<RestingPose> restingPoses(const IndexedMesh& mesh, const RestingPoseOptions& options) {
    const MassProperties mass = massProperties(mesh);
    if (!(std::abs(mass.volume) > 0.0)) throw Error("resting poses: the mesh bounds no volume");
    const Eigen::Vector3d com = mass.centreOfMass;

    std::vector<double> coords(3 * mesh.vertices.size());
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        const Eigen::Vector3f p = mesh.vertices.position(i);
        coords[3 * i] = p.x();
        coords[3 * i + 1] = p.y();
        coords[3 * i + 2] = p.z();
    }
    std::vector<Eigen::Vector3d> points;
    const std::vector<HullTriangle> hull = convexHull(coords, points);
    if (hull.size() < 4) throw Error("resting poses: the hull is degenerate");
    const double scale = mesh.vertices.bounds().diagonal();

    // Edge adjacency, then coplanar neighbours merged into facets.
    std::map<std::pair<int, int>, int> edgeOwner;  // directed edge -> triangle
    for (std::size_t t = 0; t < hull.size(); ++t) {
        for (int k = 0; k < 3; ++k) edgeOwner[{hull[t].v[static_cast<std::size_t>(k)], hull[t].v[static_cast<std::size_t>((k + 1) % 3)]}] = static_cast<int>(t);
    }
    auto across = [&](int a, int b) {
        const auto it = edgeOwner.find({b, a});
        return it == edgeOwner.end() ? -1 : it->second;
    };
    std::vector<int> parent(hull.size());
    std::iota(parent.begin(), parent.end(), 0);
    for (std::size_t t = 0; t < hull.size(); ++t) {
        for (int k = 0; k < 3; ++k) {
            const int u = across(hull[t].v[static_cast<std::size_t>(k)], hull[t].v[static_cast<std::size_t>((k + 1) % 3)]);
            if (u < 0) continue;
            const HullTriangle& o = hull[static_cast<std::size_t>(u)];
            if (hull[t].normal.dot(o.normal) > 1.0 - 1e-10 && std::abs(hull[t].offset - o.offset) < 1e-9 * scale) {
                parent[static_cast<std::size_t>(findRoot(parent, static_cast<int>(t)))] = findRoot(parent, u);
            }
        }
    }
    std::vector<int> facetOf(hull.size(), -1);
    std::vector<Facet> facets;
    for (std::size_t t = 0; t < hull.size(); ++t) {
        const int root = findRoot(parent, static_cast<int>(t));
        if (facetOf[static_cast<std::size_t>(root)] < 0) {
            facetOf[static_cast<std::size_t>(root)] = static_cast<int>(facets.size());
            Facet f;
            f.normal = hull[static_cast<std::size_t>(root)].normal;
            f.offset = hull[static_cast<std::size_t>(root)].offset;
            facets.push_back(f);
        }
        facetOf[t] = facetOf[static_cast<std::size_t>(root)];
        facets[static_cast<std::size_t>(facetOf[t])].triangles.push_back(static_cast<int>(t));
    }
    for (std::size_t t = 0; t < hull.size(); ++t) {
        Facet& f = facets[static_cast<std::size_t>(facetOf[t])];
        const HullTriangle& h = hull[t];
        f.solidAngle += solidAngle(points[static_cast<std::size_t>(h.v[0])] - com, points[static_cast<std::size_t>(h.v[1])] - com,
                                   points[static_cast<std::size_t>(h.v[2])] - com);
        for (int k = 0; k < 3; ++k) {
            const int a = h.v[static_cast<std::size_t>(k)], b = h.v[static_cast<std::size_t>((k + 1) % 3)];
            const int u = across(a, b);
            const int other = u < 0 ? -1 : facetOf[static_cast<std::size_t>(u)];
            if (other != facetOf[t]) f.boundary.push_back({a, b, other});
        }
    }

    // Stability of each facet, and where an unstable one tips.
    for (Facet& f : facets) {
        const Eigen::Vector3d p = com - (f.normal.dot(com) - f.offset) * f.normal;
        bool inside = true;
        double nearest = std::numeric_limits<double>::max();
        const Facet::Edge* tipEdge = nullptr;
        double tipOutside = -std::numeric_limits<double>::max();
        for (const Facet::Edge& e : f.boundary) {
            const Eigen::Vector3d& a = points[static_cast<std::size_t>(e.a)];
            const Eigen::Vector3d& b = points[static_cast<std::size_t>(e.b)];
            // Counter-clockwise boundary seen from outside: the interior is to the left.
            const double side = f.normal.dot((b - a).cross(p - a)) / (b - a).norm();
            if (side < 0.0) inside = false;
            const double d = pointSegmentDistance(p, a, b);
            // The tipping edge: the nearest one; among equally near (a corner region) the one
            // the projection is farthest outside of.
            if (d < nearest - 1e-12 || (d <= nearest + 1e-12 && -side > tipOutside)) {
                nearest = std::min(nearest, d);
                tipOutside = -side;
                tipEdge = &e;
            }
        }
        f.margin = inside ? nearest : -nearest;
        f.stable = inside && nearest >= options.minMargin;
        f.next = (!f.stable && tipEdge) ? tipEdge->neighbour : -1;
    }

    // Roll every facet to its resting facet; the centre of mass drops at every step, so no
    // path repeats a facet (a repeat from rounding ends the path where it is).
    std::vector<double> captured(facets.size(), 0.0);
    for (std::size_t start = 0; start < facets.size(); ++start) {
        int f = static_cast<int>(start);
        for (std::size_t steps = 0; steps <= facets.size(); ++steps) {
            const Facet& cur = facets[static_cast<std::size_t>(f)];
            if (cur.stable || cur.next < 0) break;
            f = cur.next;
        }
        if (facets[static_cast<std::size_t>(f)].stable) captured[static_cast<std::size_t>(f)] += facets[start].solidAngle;
    }
    const double total = std::accumulate(captured.begin(), captured.end(), 0.0);
    if (!(total > 0.0)) {
        if (options.minMargin > 0.0) return restingPoses(mesh, RestingPoseOptions{0.0});
        throw Error("resting poses: no stable facet found (degenerate hull?)");
    }

    std::vector<RestingPose> poses;
    for (std::size_t i = 0; i < facets.size(); ++i) {
        if (!facets[i].stable || captured[i] <= 0.0) continue;
        const Facet& f = facets[i];
        RestingPose pose;
        pose.normal = f.normal;
        pose.offset = f.offset;
        pose.probability = captured[i] / total;
        pose.margin = f.margin;
        pose.height = f.offset - f.normal.dot(com);
        std::vector<int> corners;
        for (const Facet::Edge& e : f.boundary) corners.push_back(e.a);
        std::sort(corners.begin(), corners.end());
        corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
        for (int c : corners) pose.support.push_back(points[static_cast<std::size_t>(c)]);
        poses.push_back(std::move(pose));
    }
    std::sort(poses.begin(), poses.end(), [](const RestingPose& a, const RestingPose& b) {
        if (a.probability != b.probability) return a.probability > b.probability;
        return std::lexicographical_compare(a.normal.data(), a.normal.data() + 3, b.normal.data(), b.normal.data() + 3);
    });
    return poses;
}

Eigen::Matrix3d restingRotation(const RestingPose& pose, double yaw) {
    // FromTwoVectors loses precision for nearly opposite vectors, so a normal pointing up is
    // first turned over exactly (a half turn about x) and then brought down the short way.
    Eigen::Matrix3d flip = Eigen::Matrix3d::Identity();
    if (pose.normal.z() > 0.0) flip.diagonal() << 1.0, -1.0, -1.0;
    const Eigen::Vector3d n = (flip * pose.normal).normalized();
    const Eigen::Matrix3d down =
        Eigen::Quaterniond::FromTwoVectors(n, -Eigen::Vector3d::UnitZ()).toRotationMatrix() * flip;
    return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * down;
}

}  // namespace lithoscan::synth
