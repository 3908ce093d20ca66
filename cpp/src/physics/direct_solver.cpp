#include "physics/direct_solver.h"

#include <mutex>

namespace scp {
namespace {

std::mutex& dantzig_mutex() {
    static std::mutex mutex;
    return mutex;
}

}  // namespace

void DirectSolver::createMLCPFast(const btContactSolverInfo& info) {
    btMultiBodyMLCPConstraintSolver::createMLCPFast(info);
    // Sequential impulse stores a row's CFM scaled by its inverse effective mass (m_cfm = cfm * m_jacDiagABInv)
    // and converges to (A + diag(cfm)) x = b; the same diagonal here, in place of Bullet's global_cfm / dt.
    const btScalar bullet_cfm = info.m_globalCfm / info.m_timeStep;
    for (int i = 0; i < m_multiBodyAllConstraintPtrArray.size(); ++i) {
        const btMultiBodySolverConstraint& row = *m_multiBodyAllConstraintPtrArray[i];
        const btScalar own_cfm = row.m_jacDiagABInv != 0 ? row.m_cfm / row.m_jacDiagABInv : 0;
        m_multiBodyA.setElem(i, i, m_multiBodyA(i, i) - bullet_cfm + own_cfm);
    }
}

bool DirectSolver::solveMLCP(const btContactSolverInfo& info) {
    std::lock_guard<std::mutex> lock(dantzig_mutex());
    return btMultiBodyMLCPConstraintSolver::solveMLCP(info);
}

}  // namespace scp
