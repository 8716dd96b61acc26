#pragma once
// LDL' of a sparse symmetric matrix whose pattern is fixed, for the interior point's Newton
// systems (one pattern per run, a factorization per iteration). It is Eigen's up-looking
// simplicial LDL' (SimplicialCholesky_impl.h, after Tim Davis' LDL) with its symbolic work
// done once: the elimination tree, each row's pattern of L in topological order, the slot of
// each entry of L. The numeric factorization then runs the same arithmetic in the same order
// as Eigen's (its factors and solutions are bit-identical, tst_lp staticLdltMatchesEigen) without
// walking the tree at every factorization: on the paper scene's LPs (N = 1,540, nnz(L) = 8,818)
// the walk was most of the factorization's time (docs/benchmarks.md).

#include <Eigen/Sparse>
#include <vector>

namespace maxload {

class StaticLdlt {
public:
    using SpMat = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

    /// The symbolic analysis of `upper`'s pattern: its upper triangle (column k holds rows <= k),
    /// compressed, as Eigen's SimplicialLDLT<SpMat, Upper, NaturalOrdering> reads it.
    explicit StaticLdlt(const SpMat& upper);
    /// The numeric factorization of a matrix of the analysed pattern; false on a zero pivot.
    bool factorize(const SpMat& upper);
    /// The same for a quasi-definite matrix [-H A'; A D] (H, D positive definite) whose pivots'
    /// signs are known (`signs`, -1 or +1 per row in the analysed order). In exact arithmetic
    /// every pivot has its sign and a magnitude of at least the regularization `delta`
    /// (Vanderbei 1995); a pivot of the wrong sign no larger than delta, zero included, is
    /// rounding's (where the diagonal spans 1e-10..1e20 the Schur complement can cancel to
    /// nothing) and is replaced by signs[k] * delta: the factors are then those of the matrix
    /// plus a diagonal of rank r (r pivots replaced), which r + 1 GMRES steps preconditioned by
    /// them remove. Returns the number of pivots replaced, -1 if one is not finite.
    int factorizeQuasiDefinite(const SpMat& upper, const std::vector<signed char>& signs,
                               double delta);
    /// x := A^-1 x with the last factorization.
    void solveInPlace(Eigen::VectorXd& x) const;
    int factorNonZeros() const { return static_cast<int>(Li_.size()); }

private:
    /// The up-looking elimination; `pivot(k, d)` gives the pivot to keep for d. -1: a zero one.
    template <class Pivot> int eliminate(const SpMat& upper, const Pivot& pivot);

    int n_ = 0;
    std::vector<int> Lp_, Li_; ///< L's column starts and row indices (unit diagonal out)
    std::vector<int> rowStart_,
        rowCols_;               ///< per row k: the columns i < k of L(k, i) != 0, in order
    std::vector<int> rowSlots_; ///< the slot in Lx_ of each of them
    std::vector<double> Lx_, D_;
    std::vector<double> y_; ///< the factorization's dense work row
    bool ok_ = false;
};

} // namespace maxload
