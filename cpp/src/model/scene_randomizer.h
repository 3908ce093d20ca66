// Scene randomisation: the same furniture with the movable objects moved, reproducibly from a seed.
#pragma once

#include <cstdint>

#include "model/model.h"

namespace scp {

// Moves each movable object (file order) to a random position and yaw on the static surface it rests on (the
// highest static part whose top is within 2 cm of the object's bottom, under its centre), clear of other static
// parts and of the other objects; on the floor it stays in its room. An object with no support, or for which 200
// draws find no clear place, stays where the file puts it. Returns the number of objects moved.
int randomize_objects(SceneDesc& scene, uint64_t seed);

}  // namespace scp
