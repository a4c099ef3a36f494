// riccati.hpp — stabilising solutions of the continuous and discrete algebraic Riccati
// equations for the 4-state, 1-input lateral model, in double precision, with a residual check.
#pragma once

#include <string>

#include "lateral_model.hpp"

namespace latctl {

/** The LQR weights: Q = diag(q) (each ≥ 0), R = r (> 0). */
struct LqrWeights {
    Vec4 q;
    double r;
};

/**
 * A solved Riccati equation. `ok` is true only when P is the stabilising solution (every
 * closed-loop eigenvalue strictly stable) and `relative_residual` < kMaxRelativeResidual;
 * otherwise `error` says which of the two failed.
 *
 * Relative residual (Frobenius norms):
 *   CARE  ‖AᵀP + PA − PBR⁻¹BᵀP + Q‖ / (‖AᵀP‖ + ‖PA‖ + ‖PBR⁻¹BᵀP‖ + ‖Q‖)
 *   DARE  ‖AᵀPA − P − AᵀPB(R+BᵀPB)⁻¹BᵀPA + Q‖ / (‖AᵀPA‖ + ‖P‖ + ‖AᵀPB(R+BᵀPB)⁻¹BᵀPA‖ + ‖Q‖)
 * i.e. the residual measured against the size of the terms that cancel in it.
 */
struct RiccatiSolution {
    bool ok = false;
    Mat4 p = Mat4::Zero();
    Eigen::RowVector4d k = Eigen::RowVector4d::Zero();  ///< δ = −K e
    double relative_residual = 0.0;
    std::string error;
};

constexpr double kMaxRelativeResidual = 1e-9;

/**
 * CARE, K = R⁻¹BᵀP. Method: the matrix sign function of the Hamiltonian (Newton iteration with
 * determinant scaling) gives the stable invariant subspace and so P; Newton–Kleinman steps
 * (Lyapunov equations solved exactly through their 16×16 Kronecker form) then refine P while
 * the residual still falls. Cost: a few dozen 8×8 inversions and 16×16 LU solves.
 */
RiccatiSolution solve_care(const ContinuousModel &c, const LqrWeights &w);

/**
 * DARE, K = (R + BdᵀPBd)⁻¹BdᵀPAd. Method: the structure-preserving doubling algorithm, then
 * Newton (Hewer) steps through the Stein equation's Kronecker form while the residual falls.
 */
RiccatiSolution solve_dare(const DiscreteModel &d, const LqrWeights &w);

}  // namespace latctl
