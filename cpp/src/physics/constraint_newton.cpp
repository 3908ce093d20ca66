#include "physics/constraint_newton.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace scp {

namespace {

// How close to its full length a step that kept every zone must come to count as landing on the minimum (5 %
// stopped short enough to move a 1 s drive by 3 mm; 1e-3 and 1e-6 take the same steps).
constexpr double kExactStep = 1e-3;

// A row's impulse and cost at velocity error x (see the header); quadratic: whether x is in the zone whose
// cost is x^2 / (2 R).
double row_impulse(RowKind kind, double x, double regularization, double bound, char& quadratic, double& cost) {
    if (kind == RowKind::Unilateral) {
        quadratic = x < 0.0;
        cost = quadratic ? 0.5 * x * x / regularization : 0.0;
        return quadratic ? -x / regularization : 0.0;
    }
    if (bound <= 0.0) {
        quadratic = 0;
        cost = 0.0;
        return 0.0;
    }
    if (std::fabs(x) <= regularization * bound) {
        quadratic = 1;
        cost = 0.5 * x * x / regularization;
        return -x / regularization;
    }
    quadratic = 0;
    cost = bound * std::fabs(x) - 0.5 * regularization * bound * bound;
    return x > 0.0 ? -bound : bound;
}

}  // namespace

void ConstraintRows::clear(int dofs) {
    // The buffers keep their capacity (their length) from island to island and step to step.
    kind.clear();
    bound_by.clear();
    friction.clear();
    if (jacobian.cols() != dofs) jacobian.resize(jacobian.rows(), dofs);
}

int ConstraintRows::add(RowKind row_kind, double row_target, double row_regularization, double row_bound,
                        double warm) {
    const int index = rows();
    const int capacity = static_cast<int>(jacobian.rows());
    if (index >= capacity) {
        // Grow by doubling; conservativeResize keeps the rows written so far.
        const int grown = std::max(8, 2 * capacity);
        jacobian.conservativeResize(grown, Eigen::NoChange);
        target.conservativeResize(grown);
        regularization.conservativeResize(grown);
        bound.conservativeResize(grown);
        warm_impulse.conservativeResize(grown);
    }
    jacobian.row(index).setZero();
    target[index] = row_target;
    regularization[index] = row_regularization;
    bound[index] = row_bound;
    warm_impulse[index] = warm;
    kind.push_back(row_kind);
    return index;
}

void ConstraintRows::index_nonzeros() {
    const int m = rows();
    nonzero_begin.resize(m + 1);
    nonzero_column.clear();
    for (int i = 0; i < m; ++i) {
        nonzero_begin[i] = static_cast<int>(nonzero_column.size());
        for (int c = 0; c < jacobian.cols(); ++c)
            if (jacobian(i, c) != 0.0) nonzero_column.push_back(c);
    }
    nonzero_begin[m] = static_cast<int>(nonzero_column.size());
}

void ConstraintNewton::multiply(const ConstraintRows& rows, const Eigen::VectorXd& v, Eigen::VectorXd& out) const {
    const int m = rows.rows();
    out.resize(m);
    for (int i = 0; i < m; ++i) {
        double sum = 0.0;
        for (int k = rows.nonzero_begin[i]; k < rows.nonzero_begin[i + 1]; ++k) {
            const int c = rows.nonzero_column[k];
            sum += rows.jacobian(i, c) * v[c];
        }
        out[i] = sum;
    }
}

void ConstraintNewton::multiply_transpose(const ConstraintRows& rows, const Eigen::VectorXd& lambda,
                                          Eigen::VectorXd& out) const {
    out.setZero(rows.jacobian.cols());
    for (int i = 0; i < rows.rows(); ++i) {
        if (lambda[i] == 0.0) continue;
        for (int k = rows.nonzero_begin[i]; k < rows.nonzero_begin[i + 1]; ++k) {
            const int c = rows.nonzero_column[k];
            out[c] += rows.jacobian(i, c) * lambda[i];
        }
    }
}

int ConstraintRows::add_friction(double row_target, double row_regularization, double mu, int normal_row,
                                 double warm) {
    const int index = add(RowKind::Bounded, row_target, row_regularization, 0.0, warm);
    bound_by.resize(index + 1, -1);
    friction.resize(index + 1, 0.0);
    bound_by[index] = normal_row;
    friction[index] = mu;
    return index;
}

void ConstraintNewton::prepare(const Eigen::MatrixXd& mass) {
    mass_ = &mass;
    mass_factor_.compute(mass);
}

double ConstraintNewton::inverse_effective_mass(const RowMatrixXd& jacobian, int row) {
    scratch_ = jacobian.row(row).transpose();
    mass_factor_.matrixL().solveInPlace(scratch_);
    return scratch_.squaredNorm();
}

void ConstraintNewton::set_point(const Eigen::VectorXd& v, const Eigen::VectorXd& v_free, const ConstraintRows& rows) {
    displacement_ = v - v_free;
    residual_.noalias() = *mass_ * displacement_;
    multiply(rows, v, error_);
    error_ -= rows.target.head(rows.rows());
}

double ConstraintNewton::evaluate(const ConstraintRows& rows, Eigen::VectorXd& impulse, std::vector<char>& quadratic) {
    const int m = rows.rows();
    double cost = 0.5 * displacement_.dot(residual_);
    impulse.resize(m);
    quadratic.resize(m);
    for (int i = 0; i < m; ++i) {
        double row_cost = 0.0;
        impulse[i] = row_impulse(rows.kind[i], error_[i], rows.regularization[i], bound_[i], quadratic[i],
                                 row_cost);
        cost += row_cost;
    }
    return cost;
}

double ConstraintNewton::line_search(const Eigen::VectorXd& d, const ConstraintRows& rows) {
    // phi'(alpha) = alpha d'Md + d'M(v - v_free) - sum_i lambda_i(x_i + alpha delta_i) delta_i is nondecreasing and
    // piecewise linear: each row adds a linear piece per zone, changing where x_i + alpha delta_i crosses a zone
    // edge. Walking the pieces in the order of those crossings finds its root exactly.
    const int m = rows.rows();
    m_direction_.noalias() = *mass_ * d;
    double slope = d.dot(m_direction_);
    double intercept = displacement_.dot(m_direction_);
    multiply(rows, d, slope_);
    events_.clear();
    // A row's piece in a zone: (slope, intercept) of its term -lambda(x + alpha delta) delta.
    auto piece = [&](int i, int zone, double& s, double& c) {
        const double x = error_[i], delta = slope_[i], r = rows.regularization[i];
        if (zone == 0) {  // quadratic
            s = delta * delta / r;
            c = x * delta / r;
        } else {  // zone -1 / +1: saturated at impulse +F / -F (bounded rows); inactive unilateral rows: zero
            s = 0.0;
            c = rows.kind[i] == RowKind::Bounded ? zone * bound_[i] * delta : 0.0;
        }
    };
    // The zone a row is in just after alpha = 0, moving by delta: -1 below the quadratic zone, 0 in it, +1 above
    // (unilateral rows: 0 or +1); a row on a zone's edge is in the zone it moves into.
    auto zone_after = [&](int i, double x, double delta) {
        if (rows.kind[i] == RowKind::Unilateral) return x < 0.0 || (x == 0.0 && delta < 0.0) ? 0 : 1;
        const double edge = rows.regularization[i] * bound_[i];
        if (x < -edge || (x == -edge && delta < 0.0)) return -1;
        if (x > edge || (x == edge && delta > 0.0)) return 1;
        return 0;
    };
    for (int i = 0; i < m; ++i) {
        const double delta = slope_[i];
        if (delta == 0.0) continue;
        if (rows.kind[i] == RowKind::Bounded && bound_[i] <= 0.0) continue;
        const double x = error_[i];
        int zone = zone_after(i, x, delta);
        double s = 0.0, c = 0.0;
        piece(i, zone, s, c);
        slope += s;
        intercept += c;
        // Zone edges ahead, in the order they are met.
        double edges[2];
        int count = 0;
        if (rows.kind[i] == RowKind::Unilateral) {
            edges[count++] = 0.0;
        } else {
            const double edge = rows.regularization[i] * bound_[i];
            if (delta > 0.0) {
                edges[count++] = -edge;
                edges[count++] = edge;
            } else {
                edges[count++] = edge;
                edges[count++] = -edge;
            }
        }
        for (int k = 0; k < count; ++k) {
            const double alpha = (edges[k] - x) / delta;
            if (!(alpha > 0.0)) continue;
            const int next = rows.kind[i] == RowKind::Unilateral ? (delta < 0.0 ? 0 : 1)
                                                                 : zone + (delta > 0.0 ? 1 : -1);
            if (next == zone || next < -1 || next > 1) continue;
            double s_next = 0.0, c_next = 0.0;
            piece(i, next, s_next, c_next);
            events_.push_back({alpha, s_next - s, c_next - c});
            s = s_next;
            c = c_next;
            zone = next;
        }
    }
    if (intercept >= 0.0) return 0.0;  // not a descent direction (at the minimum already)
    // Most steps end on their first piece: no sorting then.
    double first_event = std::numeric_limits<double>::infinity();
    for (const Event& event : events_) first_event = std::min(first_event, event.alpha);
    if (slope > 0.0 && -intercept / slope <= first_event) return -intercept / slope;
    std::sort(events_.begin(), events_.end(), [](const Event& a, const Event& b) { return a.alpha < b.alpha; });
    for (const Event& event : events_) {
        if (slope > 0.0 && -intercept / slope <= event.alpha) return -intercept / slope;
        slope += event.slope;
        intercept += event.intercept;
    }
    return slope > 0.0 ? -intercept / slope : 0.0;
}

void ConstraintNewton::refresh_friction_bounds(const ConstraintRows& rows, const Eigen::VectorXd& impulse) {
    for (size_t i = 0; i < rows.bound_by.size(); ++i)
        if (rows.bound_by[i] >= 0) bound_[i] = rows.friction[i] * std::max(0.0, impulse[rows.bound_by[i]]);
}

NewtonResult ConstraintNewton::solve(const Eigen::VectorXd& v_free, const ConstraintRows& rows,
                                     const NewtonOptions& options, Eigen::VectorXd& v, Eigen::VectorXd& impulse) {
    NewtonResult result;
    const int m = rows.rows();
    const Eigen::MatrixXd& mass = *mass_;
    // Bounds: a motor's own; a friction row's, mu times its normal's impulse, from the warm start at first.
    bound_ = rows.bound.head(m);
    const bool any_friction = !rows.bound_by.empty();
    if (any_friction) refresh_friction_bounds(rows, rows.warm_impulse);
    v = v_free;
    set_point(v, v_free, rows);
    double cost = evaluate(rows, impulse, quadratic_);
    if (m > 0 && rows.warm_impulse.head(m).any()) {
        // Start from last step's impulses where that is better than from none (MuJoCo's warm start rule).
        multiply_transpose(rows, rows.warm_impulse, direction_);
        mass_factor_.solveInPlace(direction_);
        warm_ = v_free + direction_;
        set_point(warm_, v_free, rows);
        const double warm_cost = evaluate(rows, scratch_impulse_, previous_quadratic_);
        if (warm_cost < cost) {
            v = warm_;
            cost = warm_cost;
            impulse = scratch_impulse_;
            quadratic_ = previous_quadratic_;
        } else {
            set_point(v, v_free, rows);
        }
    }
    if (m == 0) {
        result.converged = true;
        return result;
    }

    // Newton steps. A step that kept every row in its zone and went the full Newton length has landed on the
    // minimum (the cost is quadratic there), so no further step is needed to confirm it.
    std::vector<char>& zones = previous_quadratic_;
    while (result.iterations < options.max_iterations) {
        multiply_transpose(rows, impulse, gradient_);
        gradient_ = residual_ - gradient_;
        // M + sum J_i' J_i / R_i over the quadratic rows, from each row's nonzero entries (lower triangle).
        hessian_ = mass;
        for (int i = 0; i < m; ++i) {
            if (!quadratic_[i]) continue;
            const double weight = 1.0 / rows.regularization[i];
            for (int k = rows.nonzero_begin[i]; k < rows.nonzero_begin[i + 1]; ++k) {
                const int a = rows.nonzero_column[k];
                const double scaled = rows.jacobian(i, a) * weight;
                for (int l = rows.nonzero_begin[i]; l < rows.nonzero_begin[i + 1]; ++l) {
                    const int b = rows.nonzero_column[l];
                    if (b <= a) hessian_(a, b) += scaled * rows.jacobian(i, b);
                }
            }
        }
        hessian_factor_.compute(hessian_);
        direction_ = -hessian_factor_.solve(gradient_);
        ++result.iterations;
        const double alpha = line_search(direction_, rows);  // also forms M d and J d
        // Move along the step, keeping M (v - v_free) and J v - r current.
        v += alpha * direction_;
        displacement_ += alpha * direction_;
        residual_ += alpha * m_direction_;
        error_ += alpha * slope_;
        zones = quadratic_;
        double next_cost = evaluate(rows, impulse, quadratic_);
        const double improvement = cost - next_cost;
        // Friction bounds follow the normal impulses (a fixed point, the one sequential impulse approaches). A
        // new bound matters only to a row at its bound, before or after: a sticking row that stays within it
        // keeps its impulse, so the point stays the minimum.
        if (any_friction) {
            stepped_zones_ = quadratic_;
            old_bound_ = bound_;
            refresh_friction_bounds(rows, impulse);
            next_cost = evaluate(rows, impulse, quadratic_);
            double change = 0.0, scale = 0.0;
            for (size_t i = 0; i < rows.bound_by.size(); ++i) {
                if (rows.bound_by[i] < 0) continue;
                scale = std::max(scale, bound_[i]);
                if (!stepped_zones_[i] || !quadratic_[i]) change = std::max(change, std::fabs(bound_[i] - old_bound_[i]));
            }
            if (stepped_zones_ != quadratic_ || change > options.friction_tolerance * scale) {
                cost = next_cost;
                continue;
            }
        }
        cost = next_cost;
        // The Newton system is stiff (rows nearly rigid), so the step lands on the minimum only to a few digits: a
        // step within kExactStep of its full length that kept every zone is taken as exact.
        const bool exact = std::fabs(alpha - 1.0) <= kExactStep && zones == quadratic_;
        const bool stalled = alpha <= 0.0 || improvement <= options.tolerance * std::max(next_cost, 1e-300);
        if (exact || stalled) {
            result.converged = true;
            break;
        }
    }
    return result;
}

}  // namespace scp
