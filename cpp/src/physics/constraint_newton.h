// One island's constraint impulses for a step, in generalized coordinates, by Newton's method on the convex
// soft-constraint problem (the velocity-level form of MuJoCo's primal):
//
//     minimise over v   1/2 (v - v_free)' M (v - v_free) + sum_i s_i(J_i v - r_i)
//
// where v_free is the velocity the step reaches without constraints, J_i v - r_i a row's velocity error and
// s_i its cost, with regularisation R_i > 0 (its constraint force mixing):
// - unilateral (contact normals, joint limits): s = x^2 / (2 R) for x < 0, else 0;
// - bounded (motors, friction): s = x^2 / (2 R) for |x| <= R F, else F |x| - R F^2 / 2 (Huber).
// A row's impulse is lambda_i = -s_i'(x_i) and M (v - v_free) = J' lambda at the minimum: the solution of the
// regularised complementarity problem (J M^-1 J' + R) lambda = r - J v_free within the bounds, which is what
// sequential impulse and the direct solver approach. A friction row's bound is mu times its normal's impulse
// (a friction box, as Bullet's rigid-body contacts have): held fixed in each Newton step and refreshed from its
// result, a fixed point as sequential impulse reaches it; with the bounds fixed the problem is convex.
// The cost is piecewise quadratic: each Newton step solves the dofs x dofs system M + sum J_i' J_i / R_i over
// the rows in their quadratic zone (a Cholesky factorisation), and an exact line search lands on the next
// zone, so a solve ends after a few steps once the active rows are found.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <vector>

namespace scp {

enum class RowKind : unsigned char { Unilateral, Bounded };

// Row-major so that a row's Jacobian is contiguous (rows are filled one at a time).
using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct ConstraintRows {
    RowMatrixXd jacobian;             // capacity x dofs; the first rows() are in use
    Eigen::VectorXd target;           // r_i: the velocity the row asks for
    Eigen::VectorXd regularization;   // R_i > 0
    Eigen::VectorXd bound;            // Bounded: F_i (impulse)
    std::vector<RowKind> kind;
    Eigen::VectorXd warm_impulse;     // a starting guess of the impulses (zero: cold)
    // Every buffer above has as many entries as the Jacobian has rows (the capacity); rows() are in use.

    // Per row, the columns where its Jacobian is not zero (set by index_nonzeros()): a motor touches one dof,
    // a wheel's contact the base and its wheel, so the Newton system is formed from a few entries per row.
    std::vector<int> nonzero_begin;   // rows() + 1 offsets into nonzero_column
    std::vector<int> nonzero_column;

    // Friction rows (add_friction): bounded by friction[i] times the impulse of row bound_by[i] (-1: not one).
    // Empty when there are none; otherwise as long as rows().
    std::vector<int> bound_by;
    std::vector<double> friction;

    int rows() const { return static_cast<int>(kind.size()); }
    void clear(int dofs);
    // Appends a row with a zero Jacobian; returns its index.
    int add(RowKind kind, double target, double regularization, double bound, double warm);
    // A bounded row within mu times the impulse of a normal row (a friction box).
    int add_friction(double target, double regularization, double mu, int normal_row, double warm);
    // Call once the Jacobian is filled.
    void index_nonzeros();
};

struct NewtonOptions {
    int max_iterations = 50;        // Newton steps
    double tolerance = 1e-10;       // relative cost change at which a solve has converged
    double friction_tolerance = 1e-6;  // relative change of the friction bounds below which they have settled
};

struct NewtonResult {
    int iterations = 0;
    bool converged = false;
};

class ConstraintNewton {
public:
    // Factorises the island's mass matrix, which must stay unchanged until the solve (it is kept by address).
    void prepare(const Eigen::MatrixXd& mass);
    // J_i M^-1 J_i': a row's inverse effective mass, for the mass of the last prepare().
    double inverse_effective_mass(const RowMatrixXd& jacobian, int row);
    // v_free: unconstrained velocity. Writes the constrained velocity to v and the row impulses to impulse.
    NewtonResult solve(const Eigen::VectorXd& v_free, const ConstraintRows& rows, const NewtonOptions& options,
                       Eigen::VectorXd& v, Eigen::VectorXd& impulse);

private:
    // out = J v, J' lambda, over the rows' nonzero entries.
    void multiply(const ConstraintRows& rows, const Eigen::VectorXd& v, Eigen::VectorXd& out) const;
    void multiply_transpose(const ConstraintRows& rows, const Eigen::VectorXd& lambda, Eigen::VectorXd& out) const;
    // Sets the friction rows' bounds from these impulses.
    void refresh_friction_bounds(const ConstraintRows& rows, const Eigen::VectorXd& impulse);
    // Moves the solve to velocity v: its displacement from v_free, M times that, and J v - r.
    void set_point(const Eigen::VectorXd& v, const Eigen::VectorXd& v_free, const ConstraintRows& rows);
    // The cost at the current point, each row's impulse and whether it is in its quadratic zone.
    double evaluate(const ConstraintRows& rows, Eigen::VectorXd& impulse, std::vector<char>& quadratic);
    // Exact minimiser along the current point + alpha d of the piecewise quadratic cost; leaves M d in
    // m_direction_ and J d in slope_.
    double line_search(const Eigen::VectorXd& d, const ConstraintRows& rows);

    Eigen::LLT<Eigen::MatrixXd> mass_factor_;
    Eigen::LLT<Eigen::MatrixXd> hessian_factor_;
    const Eigen::MatrixXd* mass_ = nullptr;
    Eigen::MatrixXd hessian_;
    Eigen::VectorXd bound_;         // per row: its bound now (Bounded rows)
    Eigen::VectorXd old_bound_;
    std::vector<char> stepped_zones_;
    Eigen::VectorXd displacement_;  // v - v_free
    Eigen::VectorXd residual_;      // M (v - v_free)
    Eigen::VectorXd warm_;
    Eigen::VectorXd scratch_impulse_;
    Eigen::VectorXd error_;      // J v - r
    Eigen::VectorXd slope_;      // J d
    Eigen::VectorXd gradient_;
    Eigen::VectorXd direction_;
    Eigen::VectorXd scratch_;
    Eigen::VectorXd m_direction_;
    std::vector<char> quadratic_;
    std::vector<char> previous_quadratic_;
    struct Event {  // where the line search's derivative changes piece
        double alpha;
        double slope;
        double intercept;
    };
    std::vector<Event> events_;
};

}  // namespace scp
