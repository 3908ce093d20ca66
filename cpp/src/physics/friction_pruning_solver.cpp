#include "physics/friction_pruning_solver.h"

namespace scp {

void prune_frictionless_pairs(btMultiBodyConstraintArray& normals, btMultiBodyConstraintArray& frictions,
                              const btContactSolverInfo& info, std::vector<int>& kept_pair) {
    // Each normal row owns the pair of friction rows at its m_frictionIndex (two friction directions, as the
    // multibody world always sets). Bullet's finish step still reads that pair for every normal row, so the
    // normal rows of frictionless contacts are pointed at one kept frictionless pair, whose impulse is zero.
    if (!(info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) || frictions.size() != 2 * normals.size()) return;
    for (int n = 0; n < normals.size(); ++n)
        if (normals[n].m_frictionIndex != 2 * n) return;  // not the layout this relies on: prune nothing

    kept_pair.resize(normals.size());
    int kept = 0;
    int frictionless_pair = -1;
    for (int n = 0; n < normals.size(); ++n) {
        const bool frictionless = frictions[2 * n].m_friction == 0.0 && frictions[2 * n + 1].m_friction == 0.0;
        if (frictionless && frictionless_pair >= 0) {
            kept_pair[n] = frictionless_pair;
            continue;
        }
        if (kept != 2 * n) {
            frictions[kept] = frictions[2 * n];
            frictions[kept + 1] = frictions[2 * n + 1];
        }
        kept_pair[n] = kept;
        if (frictionless) frictionless_pair = kept;
        kept += 2;
    }
    frictions.resizeNoInitialize(kept);
    for (int n = 0; n < normals.size(); ++n) normals[n].m_frictionIndex = kept_pair[n];
}

}  // namespace scp
