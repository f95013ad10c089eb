// The curator's corrections to the grouping (group_edits.h).
#include "processing/group_edits.h"

#include <algorithm>
#include <string>

#include "base/error.h"

namespace lithoscan::proc {
namespace {

void checkIds(const GroupingResult& g, const std::vector<int>& ids) {
    for (int id : ids)
        if (id < 0 || static_cast<std::size_t>(id) >= g.groups.size())
            throw InvalidArgument("there is no group " + std::to_string(id) + " (the grouping has " +
                                  std::to_string(g.groups.size()) + ")");
}

// Bounds and centroid from the group's points; the flags are the curator's now.
void refit(Group& group, const PointCloud& board) {
    group.bounds = {};
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::uint32_t i : group.points) {
        const Eigen::Vector3f p = board.position(i);
        group.bounds.extend(p);
        sum += p.cast<double>();
    }
    group.centroid = group.points.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(sum / static_cast<double>(group.points.size()));
    group.flags = 0;
    group.close.clear();
    group.footprintParts = 1;
    group.solidity = 1;
}

// Renumbers ids to positions; `newId[old]` is each old group's new id (-1: gone), and close
// lists follow (a neighbour that is gone, or is the group itself after a merge, is dropped).
void renumber(GroupingResult& g, const std::vector<int>& newId) {
    for (std::size_t i = 0; i < g.groups.size(); ++i) {
        Group& group = g.groups[i];
        group.id = static_cast<int>(i);
        std::vector<CloseNeighbor> kept;
        for (CloseNeighbor c : group.close) {
            if (c.group < 0 || static_cast<std::size_t>(c.group) >= newId.size()) continue;
            c.group = newId[static_cast<std::size_t>(c.group)];
            if (c.group >= 0 && c.group != group.id) kept.push_back(c);
        }
        group.close = std::move(kept);
        if (group.close.empty()) group.flags &= ~static_cast<std::uint32_t>(kGroupClose | kGroupSplit);
    }
}

}  // namespace

bool insidePolygon(std::span<const Eigen::Vector2d> polygon, double x, double y) noexcept {
    bool inside = false;
    for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
        const Eigen::Vector2d& a = polygon[i];
        const Eigen::Vector2d& b = polygon[j];
        if ((a.y() > y) != (b.y() > y) && x < (b.x() - a.x()) * (y - a.y()) / (b.y() - a.y()) + a.x()) inside = !inside;
    }
    return inside;
}

GroupingResult mergeGroups(const GroupingResult& groups, const PointCloud& board, std::vector<int> ids) {
    checkIds(groups, ids);
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    if (ids.size() < 2) throw InvalidArgument("merging needs at least two groups");
    GroupingResult out = groups;
    out.groups.clear();
    std::vector<int> newId(groups.groups.size(), -1);
    for (const Group& g : groups.groups) {
        const bool merged = std::binary_search(ids.begin(), ids.end(), g.id);
        if (merged && g.id != ids.front()) {
            newId[static_cast<std::size_t>(g.id)] = newId[static_cast<std::size_t>(ids.front())];
            continue;
        }
        newId[static_cast<std::size_t>(g.id)] = static_cast<int>(out.groups.size());
        out.groups.push_back(g);
        if (!merged) continue;
        Group& m = out.groups.back();
        for (std::size_t k = 1; k < ids.size(); ++k) {
            const auto& more = groups.groups[static_cast<std::size_t>(ids[k])].points;
            m.points.insert(m.points.end(), more.begin(), more.end());
        }
        std::sort(m.points.begin(), m.points.end());
        refit(m, board);
    }
    renumber(out, newId);
    return out;
}

GroupingResult splitGroup(const GroupingResult& groups, const PointCloud& board, int id, std::span<const Eigen::Vector2d> lasso) {
    checkIds(groups, {id});
    if (lasso.size() < 3) throw InvalidArgument("a lasso needs at least three corners");
    const Group& g = groups.groups[static_cast<std::size_t>(id)];
    Group inside = g, outside = g;
    inside.points.clear();
    outside.points.clear();
    for (std::uint32_t i : g.points) {
        const Eigen::Vector3f p = board.position(i);
        (insidePolygon(lasso, p.x(), p.y()) ? inside : outside).points.push_back(i);
    }
    if (inside.points.empty()) throw InvalidArgument("the lasso holds none of group " + std::to_string(id) + "'s points");
    if (outside.points.empty()) throw InvalidArgument("the lasso holds all of group " + std::to_string(id) + "'s points");
    refit(inside, board);
    refit(outside, board);
    GroupingResult out = groups;
    out.groups.clear();
    std::vector<int> newId(groups.groups.size(), -1);
    for (const Group& each : groups.groups) {
        newId[static_cast<std::size_t>(each.id)] = static_cast<int>(out.groups.size());
        if (each.id != id) {
            out.groups.push_back(each);
            continue;
        }
        out.groups.push_back(std::move(outside));
        out.groups.push_back(std::move(inside));
    }
    // The old ids after the split one move up by one.
    renumber(out, newId);
    return out;
}

GroupingResult excludeGroups(const GroupingResult& groups, std::vector<int> ids) {
    checkIds(groups, ids);
    std::sort(ids.begin(), ids.end());
    GroupingResult out = groups;
    out.groups.clear();
    std::vector<int> newId(groups.groups.size(), -1);
    for (const Group& g : groups.groups) {
        if (std::binary_search(ids.begin(), ids.end(), g.id)) {
            out.strayPoints += g.points.size();
            ++out.strayClusters;
            continue;
        }
        newId[static_cast<std::size_t>(g.id)] = static_cast<int>(out.groups.size());
        out.groups.push_back(g);
    }
    renumber(out, newId);
    return out;
}

}  // namespace lithoscan::proc
