#include "bench_reconstruction_cgal_support.h"

#include <array>
#include <iterator>
#include <utility>
#include <vector>

#include <CGAL/Advancing_front_surface_reconstruction.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_data_structure_3.h>
#include <CGAL/version.h>

namespace lithoscan::bench {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
#ifdef CGAL_LINKED_WITH_TBB
using Concurrency = CGAL::Parallel_tag;
#else
using Concurrency = CGAL::Sequential_tag;
#endif
// What CGAL::advancing_front_surface_reconstruction(b, e, out) builds, with the triangulation's
// concurrency tag added: the vertex base's info() is the input index.
using Vb = CGAL::Advancing_front_surface_reconstruction_vertex_base_3<K>;
using Cb = CGAL::Advancing_front_surface_reconstruction_cell_base_3<K>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb, Concurrency>;
using Delaunay = CGAL::Delaunay_triangulation_3<K, Tds>;
using Reconstruction = CGAL::Advancing_front_surface_reconstruction<Delaunay>;

}  // namespace

struct CgalAdvancingFront::Impl {
    std::vector<std::pair<K::Point_3, std::size_t>> points;
    std::vector<std::array<std::size_t, 3>> faces;
    CGAL::Bbox_3 box;
};

CgalAdvancingFront::CgalAdvancingFront(const PointCloud& cloud) : impl_(std::make_unique<Impl>()) {
    impl_->points.reserve(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        impl_->points.emplace_back(K::Point_3(cloud.xs()[i], cloud.ys()[i], cloud.zs()[i]), i);
        impl_->box += impl_->points.back().first.bbox();
    }
}

CgalAdvancingFront::~CgalAdvancingFront() = default;

void CgalAdvancingFront::reconstruct(const AdvancingFrontOptions& o) {
#ifdef CGAL_LINKED_WITH_TBB
    // The lock grid CGAL's parallel insertion needs (50 cells a side, as in CGAL's examples).
    Delaunay::Lock_data_structure locks(impl_->box, 50);
    Delaunay dt(impl_->points.begin(), impl_->points.end(), &locks);
#else
    Delaunay dt(impl_->points.begin(), impl_->points.end());
#endif
    Reconstruction afsr(dt);
    afsr.run(o.radiusRatioBound, o.beta);
    impl_->faces.clear();
    CGAL::write_triple_indices(std::back_inserter(impl_->faces), afsr);
}

IndexedMesh CgalAdvancingFront::mesh() const {
    IndexedMesh m;
    const auto& pts = impl_->points;
    m.vertices.resize(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
        const K::Point_3& p = pts[i].first;
        m.vertices.setPosition(i, Eigen::Vector3f(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                                  static_cast<float>(p.z())));
    }
    m.triangles.reserve(impl_->faces.size());
    for (const auto& f : impl_->faces)
        m.triangles.push_back({static_cast<std::uint32_t>(f[0]), static_cast<std::uint32_t>(f[1]),
                               static_cast<std::uint32_t>(f[2])});
    return m;
}

const char* cgalVersion() noexcept { return CGAL_VERSION_STR; }

bool cgalParallel() noexcept {
#ifdef CGAL_LINKED_WITH_TBB
    return true;
#else
    return false;
#endif
}

}  // namespace lithoscan::bench
