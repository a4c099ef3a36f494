// riccati.cpp — CARE by the Hamiltonian sign function, DARE by doubling; both Newton-refined.
#include "riccati.hpp"

#include <cmath>
#include <cstdio>

namespace latctl {
namespace {

using Mat8 = Eigen::Matrix<double, 8, 8>;
using Mat16 = Eigen::Matrix<double, 16, 16>;

constexpr int kMaxSignIterations = 100;
constexpr int kMaxDoublingIterations = 100;
constexpr int kMaxNewtonSteps = 8;

// The symmetric part, evaluated into the argument's own matrix type.
template <typename Derived>
typename Derived::PlainObject symmetric_part(const Eigen::MatrixBase<Derived> &m)
{
    return 0.5 * (m + m.transpose());
}

// vec() stacks columns; (I ⊗ X + Y ⊗ I) vec(P) = vec(XP + PYᵀ).
Mat16 kron(const Mat4 &x, const Mat4 &y)
{
    Mat16 k;
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            k.block<4, 4>(4 * i, 4 * j) = x(i, j) * y;
        }
    }
    return k;
}

Mat4 unvec(const Eigen::Matrix<double, 16, 1> &v) { return Eigen::Map<const Mat4>(v.data()); }

Eigen::Matrix<double, 16, 1> vec(const Mat4 &m)
{
    return Eigen::Map<const Eigen::Matrix<double, 16, 1>>(m.data());
}

// ---- CARE -----------------------------------------------------------------------------------

// A Riccati residual and the size of the terms that cancel in it.
struct ResidualTerms {
    Eigen::MatrixXd residual;
    double scale;
};

ResidualTerms care_terms(const ContinuousModel &c, const LqrWeights &w, const Mat4 &p)
{
    const Mat4 q = w.q.asDiagonal();
    const Mat4 atp = c.a.transpose() * p;
    const Mat4 pa = p * c.a;
    const Eigen::Vector4d pb = p * c.b;
    const Mat4 pgp = pb * pb.transpose() / w.r;
    return {atp + pa - pgp + q, atp.norm() + pa.norm() + pgp.norm() + q.norm()};
}

double care_relative_residual(const ContinuousModel &c, const LqrWeights &w, const Mat4 &p)
{
    const ResidualTerms t = care_terms(c, w, p);
    return t.residual.norm() / t.scale;
}

// P from the stable invariant subspace of H = [[A, −G], [−Q, −Aᵀ]] given by sign(H) = −I on it.
bool care_by_sign_function(const ContinuousModel &c, const LqrWeights &w, Mat4 *p)
{
    Mat8 h;
    h.topLeftCorner<4, 4>() = c.a;
    h.topRightCorner<4, 4>() = -(c.b * c.b.transpose()) / w.r;
    h.bottomLeftCorner<4, 4>() = -Mat4(w.q.asDiagonal());
    h.bottomRightCorner<4, 4>() = -c.a.transpose();
    Mat8 z = h;
    bool converged = false;
    double last_change = INFINITY;
    for (int it = 0; it < kMaxSignIterations && !converged; it++) {
        Eigen::PartialPivLU<Mat8> lu(z);
        const double det = std::fabs(lu.determinant());
        if (!(det > 0.0) || !std::isfinite(det)) {
            return false;  // eigenvalue on (or numerically at) the imaginary axis
        }
        const double g = std::pow(det, -1.0 / 8.0);  // determinant scaling
        const Mat8 next = 0.5 * (g * z + lu.inverse() / g);
        const double change = (next - z).lpNorm<1>() / next.lpNorm<1>();
        // Done at full accuracy, or once the iteration has reached its rounding floor (the
        // change stops falling while already small): the Newton steps take it from there.
        converged = change <= 1e-13 || (change < 1e-8 && change >= last_change);
        last_change = change;
        z = next;
    }
    if (!converged) {
        return false;
    }
    Eigen::Matrix<double, 8, 4> lhs, rhs;
    lhs << z.topRightCorner<4, 4>(), z.bottomRightCorner<4, 4>() + Mat4::Identity();
    rhs << z.topLeftCorner<4, 4>() + Mat4::Identity(), z.bottomLeftCorner<4, 4>();
    *p = symmetric_part(lhs.colPivHouseholderQr().solve(-rhs));
    return p->allFinite();
}

// One Newton–Kleinman step: solve (A − GP)ᵀX + X(A − GP) = −(Q + PGP).
Mat4 care_newton_step(const ContinuousModel &c, const LqrWeights &w, const Mat4 &p)
{
    const Eigen::RowVector4d k = c.b.transpose() * p / w.r;
    const Mat4 ac = c.a - c.b * k;
    const Mat4 rhs = -(Mat4(w.q.asDiagonal()) + k.transpose() * w.r * k);
    const Mat16 lyap = kron(Mat4::Identity(), ac.transpose()) + kron(ac.transpose(), Mat4::Identity());
    return symmetric_part(unvec(lyap.fullPivLu().solve(vec(rhs))));
}

// ---- DARE ----------------------------------------------------------------------------------

using Eigen::MatrixXd;

ResidualTerms dare_terms(const DiscreteLqr &d, const MatrixXd &p)
{
    const MatrixXd ftpf = d.f.transpose() * p * d.f;
    const Eigen::RowVectorXd gtpf = d.g.transpose() * p * d.f;
    const double s = d.r + d.g.dot(p * d.g);
    const MatrixXd corr = gtpf.transpose() * gtpf / s;
    return {ftpf - p - corr + d.q, ftpf.norm() + p.norm() + corr.norm() + d.q.norm()};
}

double dare_relative_residual(const DiscreteLqr &d, const MatrixXd &p)
{
    const ResidualTerms t = dare_terms(d, p);
    return t.residual.norm() / t.scale;
}

Eigen::RowVectorXd dare_gain(const DiscreteLqr &d, const MatrixXd &p)
{
    return (d.g.transpose() * p * d.f) / (d.r + d.g.dot(p * d.g));
}

// Structure-preserving doubling: H_k → P quadratically when the closed loop is stable.
bool dare_by_doubling(const DiscreteLqr &d, MatrixXd *p)
{
    const Eigen::Index n = d.f.rows();
    MatrixXd a = d.f;
    MatrixXd g = d.g * d.g.transpose() / d.r;
    MatrixXd h = d.q;
    for (int it = 0; it < kMaxDoublingIterations; it++) {
        Eigen::PartialPivLU<MatrixXd> lu(MatrixXd::Identity(n, n) + g * h);
        const MatrixXd wa = lu.solve(a);                  // (I + GH)⁻¹ A
        const MatrixXd wg = lu.solve(g);                  // (I + GH)⁻¹ G
        const MatrixXd h_next = symmetric_part(h + a.transpose() * h * wa);
        g = symmetric_part(g + a * wg * a.transpose());
        a = a * wa;
        const bool converged = (h_next - h).norm() <= 1e-14 * h_next.norm();
        h = h_next;
        if (!h.allFinite()) {
            return false;
        }
        if (converged) {
            *p = h;
            return true;
        }
    }
    return false;
}

// Stein equation AᵀXA − X = −M for a stable A: X = Σ (Aᵀ)^k M A^k by squaring.
MatrixXd stein_by_squaring(MatrixXd a, const MatrixXd &m)
{
    MatrixXd x = m;
    for (int it = 0; it < kMaxDoublingIterations; it++) {
        const MatrixXd dx = a.transpose() * x * a;
        x += dx;
        a = a * a;
        if (!x.allFinite() || dx.norm() <= 1e-17 * x.norm()) {
            break;
        }
    }
    return symmetric_part(x);
}

// One Newton (Hewer) step: solve Acᵀ X Ac − X = −(Q + KᵀrK) with Ac = F − G K.
MatrixXd dare_newton_step(const DiscreteLqr &d, const MatrixXd &p)
{
    const Eigen::RowVectorXd k = dare_gain(d, p);
    const MatrixXd ac = d.f - d.g * k;
    return stein_by_squaring(ac, d.q + k.transpose() * d.r * k);
}

// ---- shared ---------------------------------------------------------------------------------

// Newton steps while they lower the residual; returns the best P seen.
template <typename Mat, typename Step, typename Residual>
Mat refine(Mat p, Step step, Residual residual)
{
    double best = residual(p);
    for (int i = 0; i < kMaxNewtonSteps && best > 0.0; i++) {
        const Mat next = step(p);
        const double r = next.allFinite() ? residual(next) : INFINITY;
        if (!(r < best)) {
            break;
        }
        best = r;
        p = next;
    }
    return p;
}

// The closed loop's eigenvalue check (skipped, for a discrete loop, when power_stable proves
// it), then the residual's.
void finish(RiccatiSolution *s, const Eigen::MatrixXd &closed_loop, bool discrete)
{
    const Eigen::VectorXcd closed_loop_eigs =
        discrete && power_stable(closed_loop, kStableSquarings) ? Eigen::VectorXcd()
                                                                 : closed_loop.eigenvalues();
    for (Eigen::Index i = 0; i < closed_loop_eigs.size(); i++) {
        const bool stable = discrete ? std::abs(closed_loop_eigs[i]) < 1.0
                                     : closed_loop_eigs[i].real() < 0.0;
        if (!stable) {
            s->error = "no stabilising solution (closed-loop eigenvalue " +
                       std::to_string(closed_loop_eigs[i].real()) + (discrete ? ", |.| >= 1)" : ", Re >= 0)");
            return;
        }
    }
    if (!(s->relative_residual < kMaxRelativeResidual)) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "not converged: relative residual %.3g >= %.0e",
                      s->relative_residual, kMaxRelativeResidual);
        s->error = buf;
        return;
    }
    s->ok = true;
}

// From a first solution p0 (when `started`): Newton-refine, take K, check the closed loop.
template <typename Mat, typename Step, typename Residual, typename Gain, typename ClosedLoop>
RiccatiSolution refined_solution(bool started, const Mat &p0, const char *no_start,
                                 bool discrete, Step step, Residual residual, Gain gain,
                                 ClosedLoop closed_loop)
{
    RiccatiSolution s;
    if (!started) {
        s.error = no_start;
        return s;
    }
    const Mat p = refine(p0, step, residual);
    s.p = p;
    s.k = gain(p);
    s.relative_residual = residual(p);
    finish(&s, closed_loop(s.k), discrete);
    return s;
}

}  // namespace

bool power_stable(Eigen::MatrixXd a, int max_squarings)
{
    constexpr double kProven = 0.5, kGiveUp = 1e4;
    for (int j = 0; j <= max_squarings; j++) {
        const double norm = a.cwiseAbs().colwise().sum().maxCoeff();  // induced 1-norm
        if (norm <= kProven) {
            return true;
        }
        if (!(norm < kGiveUp) || j == max_squarings) {
            return false;
        }
        a = a * a;
    }
    return false;
}

RiccatiSolution solve_care(const ContinuousModel &c, const LqrWeights &w)
{
    Mat4 p0;
    const bool started = care_by_sign_function(c, w, &p0);
    return refined_solution(
        started, p0, "no stabilising solution (Hamiltonian sign iteration failed)", false,
        [&](const Mat4 &p) { return care_newton_step(c, w, p); },
        [&](const Mat4 &p) { return care_relative_residual(c, w, p); },
        [&](const Mat4 &p) -> Eigen::RowVectorXd { return c.b.transpose() * p / w.r; },
        [&](const Eigen::RowVectorXd &k) -> Eigen::MatrixXd { return c.a - c.b * k; });
}

RiccatiSolution solve_dare(const DiscreteLqr &d)
{
    Eigen::MatrixXd p0;
    const bool started = dare_by_doubling(d, &p0);
    return refined_solution(
        started, p0, "no stabilising solution (doubling iteration did not converge)", true,
        [&](const Eigen::MatrixXd &p) { return dare_newton_step(d, p); },
        [&](const Eigen::MatrixXd &p) { return dare_relative_residual(d, p); },
        [&](const Eigen::MatrixXd &p) { return dare_gain(d, p); },
        [&](const Eigen::RowVectorXd &k) -> Eigen::MatrixXd { return d.f - d.g * k; });
}

}  // namespace latctl
