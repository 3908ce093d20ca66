// What a movable object stands on: the static parts of a scene as boxes, and the top a given object rests on.
// Shared by the scene randomiser (which draws new places on that top) and the push task (which draws goals on it).
#pragma once

#include <Eigen/Geometry>

#include <optional>
#include <vector>

#include "model/model.h"

namespace scp {

struct StaticPart {
    Eigen::AlignedBox3d bounds;
    bool floor = false;
};

struct SupportTop {
    int part = -1;                           // index into static_parts()
    Eigen::Vector2d low = Eigen::Vector2d::Zero();   // the top's extent (the floor's: clipped to the object's room)
    Eigen::Vector2d high = Eigen::Vector2d::Zero();
    double z = 0.0;
};

// Bounds of every part of every static element, in file order.
std::vector<StaticPart> static_parts(const SceneDesc& scene);

// The highest static part whose top lies within 2 cm of the object's bottom, under the centre of its bounds;
// on the floor, the top is clipped to the room holding that centre. None when nothing supports it.
std::optional<SupportTop> support_under(const SceneDesc& scene, const std::vector<StaticPart>& parts,
                                        const Eigen::AlignedBox3d& object_bounds);

}  // namespace scp
