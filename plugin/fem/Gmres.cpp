#include "fem/Gmres.h"

#include <cmath>
#include <stdexcept>

namespace soro::fem {

GmresResult solveGmres(const LinearOperator& A, const LinearOperator& preconditioner, const Eigen::VectorXd& b, Eigen::VectorXd& u,
                       const GmresSettings& settings) {
    if (!(settings.tolerance >= 0) || settings.restart < 1 || settings.maxProducts < 1)
        throw std::invalid_argument("solveGmres: tolerance >= 0, restart >= 1 and maxProducts >= 1 are required");
    GmresResult result;
    const double bNorm = b.norm();
    if (u.size() != b.size()) u = Eigen::VectorXd::Zero(b.size());
    if (bNorm == 0) {
        u.setZero();
        result.converged = true;
        return result;
    }
    const int m = settings.restart;
    const Eigen::Index n = b.size();
    Eigen::MatrixXd V(n, m + 1);
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m + 1, m);
    Eigen::VectorXd cs(m), sn(m), g(m + 1), w, Mw, Au;
    for (bool first = true;; first = false) {
        // The true residual at the start of a cycle (from u_0 = 0: b, without a product).
        if (first && u.isZero(0.0)) {
            Au.setZero(n);
        } else {
            A(u, Au);
            ++result.products;
        }
        Eigen::VectorXd r = b - Au;
        const double beta = r.norm();
        result.relativeResidual = beta / bNorm;
        if (result.relativeResidual <= settings.tolerance) {
            result.converged = true;
            return result;
        }
        if (result.products >= settings.maxProducts) return result;
        // Arnoldi with modified Gram-Schmidt on A M^-1, the least squares by Givens rotations.
        V.col(0) = r / beta;
        g.setZero();
        g[0] = beta;
        int k = 0;
        for (; k < m && result.products < settings.maxProducts; ++k) {
            preconditioner(V.col(k), Mw);
            A(Mw, w);
            ++result.products;
            for (int i = 0; i <= k; ++i) {
                H(i, k) = V.col(i).dot(w);
                w -= H(i, k) * V.col(i);
            }
            H(k + 1, k) = w.norm();
            // The earlier rotations on the new column, then the one that zeroes H(k + 1, k).
            for (int i = 0; i < k; ++i) {
                const double t = cs[i] * H(i, k) + sn[i] * H(i + 1, k);
                H(i + 1, k) = -sn[i] * H(i, k) + cs[i] * H(i + 1, k);
                H(i, k) = t;
            }
            const double rho = std::hypot(H(k, k), H(k + 1, k));
            const bool breakdown = H(k + 1, k) <= 1e-14 * rho;  // the Krylov space is invariant: exact solution
            if (!breakdown) V.col(k + 1) = w / H(k + 1, k);
            cs[k] = rho > 0 ? H(k, k) / rho : 1.0;
            sn[k] = rho > 0 ? H(k + 1, k) / rho : 0.0;
            H(k, k) = rho;
            H(k + 1, k) = 0;
            g[k + 1] = -sn[k] * g[k];
            g[k] = cs[k] * g[k];
            if (std::abs(g[k + 1]) <= settings.tolerance * bNorm || breakdown) {
                ++k;
                break;
            }
        }
        // u += M^-1 V y with H y = g (upper triangular, k x k).
        if (k > 0) {
            const Eigen::VectorXd y = H.topLeftCorner(k, k).triangularView<Eigen::Upper>().solve(g.head(k));
            preconditioner(V.leftCols(k) * y, Mw);
            u += Mw;
        }
    }
}

}  // namespace soro::fem
