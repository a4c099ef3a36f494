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
 * Stability proven without an eigenvalue problem: true when ‖a^(2^j)‖₁ ≤ 1/2 for some
 * j ≤ max_squarings (then ρ(a)^(2^j) ≤ ‖a^(2^j)‖₁ ≤ 1/2 < 1). A wrong "stable" needs the
 * products' rounding to reach 1/2; the squaring gives up once a power's norm reaches 1e4, so it
 * runs only on powers of modest size. false means "not proven": ρ ≥ 1, or ρ too close to 1 (or
 * a transient too large) — the caller then decides by the eigenvalues, so the answer is the
 * eigenvalues' (measured: the tables of sedan.toml and drawn cars are byte-identical).
 * Cost: at most max_squarings n×n products (a loop with ρ = 1 − 1e-6 is proven at j ≈ 21).
 */
bool power_stable(Eigen::MatrixXd a, int max_squarings);

/** The squarings the generator allows power_stable before it solves for the eigenvalues (the
 * slow loops at low speed, ρ ≈ 1 − 1e-5, need about 20). */
constexpr int kStableSquarings = 24;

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
