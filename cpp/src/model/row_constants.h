// The constraint rows' constants in physical units (docs/physics.md, "The model in physical units"). Bullet
// states its rows per step: a fraction of the position error taken back each step (error reduction) and a
// constraint force mixing added to the row's inverse effective mass over the step. A row that is a spring of
// stiffness k and a damper of k * tau (a Kelvin-Voigt element of relaxation time tau) gives, at step dt,
// exactly Bullet's own rule for a stiffness and damping (erp = dt k / (dt k + c), cfm = 1 / (dt k + c)):
//   error reduction dt / (dt + tau), constraint force mixing 1 / (k (dt + tau)),
// and a rigid row (k infinite, stated as 0) keeps the error reduction and no mixing. The step then only
// discretises one continuous model. The defaults give at 1/240 s exactly the per-step values of 0.21 and before
// (erp 0.2, friction CFM 1e-5, the direct solver's contact CFM 1e-9).
#pragma once

namespace scp {

// The step the per-step values of 0.21 and before were stated at, and the time constant that gives them.
constexpr double kReferenceStep = 1.0 / 240.0;
constexpr double kDefaultConstraintTimeConstant = 1.0 / 60.0;

// The fraction of a position error a row takes back in one step of dt.
inline double error_reduction(double dt, double time_constant) { return dt / (dt + time_constant); }

// A row's constraint force mixing (Bullet's cfm, before its division by dt) at step dt; stiffness 0: rigid.
inline double constraint_mixing(double stiffness, double dt, double time_constant) {
    return stiffness > 0.0 ? 1.0 / (stiffness * (dt + time_constant)) : 0.0;
}

}  // namespace scp
