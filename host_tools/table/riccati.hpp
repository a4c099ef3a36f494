// riccati.hpp — stabilising solutions of the continuous (4-state lateral model) and discrete
// (any state count, one input) algebraic Riccati equations, in double precision, with a
// residual check.
#pragma once

#include <string>

#include "lateral_model.hpp"

namespace latctl {

/** The LQR weights of the 4-state error model: Q = diag(q) (each ≥ 0), R = r (> 0). */
struct LqrWeights {
    Vec4 q;
    double r;
};

/** A discrete LQR problem: x[k+1] = F x[k] + G u[k], cost Σ xᵀQx + r·u². */
struct DiscreteLqr {
    Eigen::MatrixXd f;
    Eigen::VectorXd g;
    Eigen::MatrixXd q;  ///< symmetric, ≥ 0
    double r;           ///< > 0
};

/**
 * A solved Riccati equation. `ok` is true only when P is the stabilising solution (every
 * closed-loop eigenvalue strictly stable) and `relative_residual` < kMaxRelativeResidual;
 * otherwise `error` says which of the two failed.
 *
 * Relative residual (Frobenius norms):
 *   CARE  ‖AᵀP + PA − PBR⁻¹BᵀP + Q‖ / (‖AᵀP‖ + ‖PA‖ + ‖PBR⁻¹BᵀP‖ + ‖Q‖)
 *   DARE  ‖FᵀPF − P − FᵀPG(r+GᵀPG)⁻¹GᵀPF + Q‖ / (‖FᵀPF‖ + ‖P‖ + ‖FᵀPG(r+GᵀPG)⁻¹GᵀPF‖ + ‖Q‖)
 * i.e. the residual measured against the size of the terms that cancel in it.
 */
struct RiccatiSolution {
    bool ok = false;
    Eigen::MatrixXd p;
    Eigen::RowVectorXd k;  ///< u = −K x
    double relative_residual = 0.0;
    std::string error;
};

constexpr double kMaxRelativeResidual = 1e-9;

/**
 * CARE of the 4-state model, K = R⁻¹BᵀP. Method: the matrix sign function of the Hamiltonian
 * (Newton iteration with determinant scaling) gives the stable invariant subspace and so P;
 * Newton–Kleinman steps (Lyapunov equations solved exactly through their 16×16 Kronecker form)
 * then refine P while the residual still falls. Cost: a few dozen 8×8 inversions and 16×16 LU
 * solves.
 */
RiccatiSolution solve_care(const ContinuousModel &c, const LqrWeights &w);

/**
 * DARE, K = (r + GᵀPG)⁻¹GᵀPF, for n states (n ≤ 21 here). Method: the structure-preserving
 * doubling algorithm, then Newton (Hewer) steps while the residual falls, each Stein equation
 * AcᵀXAc − X = −M solved by Smith's squaring (X ← X + AᵀXA, A ← A², exact once A^(2^j) has
 * vanished to rounding). Cost: a few dozen n×n LU solves and products.
 */
RiccatiSolution solve_dare(const DiscreteLqr &d);

}  // namespace latctl
