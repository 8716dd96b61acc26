#include "lp/StaticLdlt.h"

#include <cmath>

namespace maxload {

StaticLdlt::StaticLdlt(const SpMat& a) : n_(static_cast<int>(a.cols())) {
    const int n = n_;
    // the elimination tree and L's column counts (Eigen's analyzePattern_preordered)
    std::vector<int> parent(static_cast<size_t>(n), -1), tags(static_cast<size_t>(n)),
        count(static_cast<size_t>(n), 0);
    for (int k = 0; k < n; ++k) {
        tags[size_t(k)] = k;
        for (SpMat::InnerIterator it(a, k); it; ++it) {
            int i = static_cast<int>(it.index());
            if (i >= k) continue;
            for (; tags[size_t(i)] != k; i = parent[size_t(i)]) {
                if (parent[size_t(i)] == -1) parent[size_t(i)] = k;
                ++count[size_t(i)];
                tags[size_t(i)] = k;
            }
        }
    }
    Lp_.assign(static_cast<size_t>(n) + 1, 0);
    for (int k = 0; k < n; ++k) Lp_[size_t(k) + 1] = Lp_[size_t(k)] + count[size_t(k)];
    Li_.assign(static_cast<size_t>(Lp_.back()), 0);
    // each row's pattern in the order the numeric factorization visits it (Eigen's
    // factorize_preordered: the tree walk from each entry of the column, reversed onto a stack)
    std::vector<int> pattern(static_cast<size_t>(n)), filled(static_cast<size_t>(n), 0);
    std::fill(tags.begin(), tags.end(), -1);
    rowStart_.assign(1, 0);
    rowStart_.reserve(static_cast<size_t>(n) + 1);
    rowCols_.reserve(Li_.size()), rowSlots_.reserve(Li_.size());
    for (int k = 0; k < n; ++k) {
        int top = n;
        tags[size_t(k)] = k;
        for (SpMat::InnerIterator it(a, k); it; ++it) {
            int i = static_cast<int>(it.index());
            if (i > k) continue;
            int len = 0;
            for (; tags[size_t(i)] != k; i = parent[size_t(i)]) {
                pattern[size_t(len++)] = i;
                tags[size_t(i)] = k;
            }
            while (len > 0) pattern[size_t(--top)] = pattern[size_t(--len)];
        }
        for (; top < n; ++top) {
            const int i = pattern[size_t(top)];
            const int slot = Lp_[size_t(i)] + filled[size_t(i)]++;
            Li_[size_t(slot)] = k;
            rowCols_.push_back(i);
            rowSlots_.push_back(slot);
        }
        rowStart_.push_back(static_cast<int>(rowCols_.size()));
    }
    Lx_.assign(Li_.size(), 0.0);
    D_.assign(static_cast<size_t>(n), 0.0);
    y_.assign(static_cast<size_t>(n), 0.0);
}

bool StaticLdlt::factorize(const SpMat& a) {
    ok_ = eliminate(a, [](int, double d) { return d; }) >= 0;
    return ok_;
}

int StaticLdlt::factorizeQuasiDefinite(const SpMat& a, const std::vector<signed char>& signs,
                                       double delta) {
    int replaced = 0;
    bool finite = true;
    eliminate(a, [&](int k, double d) {
        finite = finite && std::isfinite(d);
        const double sign = signs[size_t(k)];
        if (sign * d > 0.0 || std::abs(d) > delta) return d;
        ++replaced;
        return sign * delta;
    });
    ok_ = finite;
    return finite ? replaced : -1;
}

template <class Pivot> int StaticLdlt::eliminate(const SpMat& a, const Pivot& pivot) {
    const int* Lp = Lp_.data();
    const int* Li = Li_.data();
    double* Lx = Lx_.data();
    double* y = y_.data();
    for (int k = 0; k < n_; ++k) {
        y[k] = 0.0;
        for (SpMat::InnerIterator it(a, k); it; ++it)
            if (it.index() <= k) y[it.index()] += it.value(); // scatter A(0:k, k)
        double d = y[k];
        y[k] = 0.0;
        for (int r = rowStart_[size_t(k)]; r < rowStart_[size_t(k) + 1]; ++r) {
            const int i = rowCols_[size_t(r)], slot = rowSlots_[size_t(r)];
            const double yi = y[i];
            y[i] = 0.0;
            const double lki = yi / D_[size_t(i)];
            for (int p = Lp[i]; p < slot; ++p) y[Li[p]] -= Lx[p] * yi;
            d -= lki * yi;
            Lx[slot] = lki;
        }
        D_[size_t(k)] = pivot(k, d);
        if (D_[size_t(k)] == 0.0) return -1;
    }
    return 0;
}

void StaticLdlt::solveInPlace(Eigen::VectorXd& x) const {
    if (!ok_) return; // (as Eigen's solve leaves a failed factorization's right-hand side)
    const int* Lp = Lp_.data();
    const int* Li = Li_.data();
    const double* Lx = Lx_.data();
    for (int i = 0; i < n_; ++i) { // L z = x, column by column
        const double t = x(i);
        if (t != 0.0)
            for (int p = Lp[i]; p < Lp[i + 1]; ++p) x(Li[p]) -= t * Lx[p];
    }
    for (int i = 0; i < n_; ++i) x(i) = (1.0 / D_[size_t(i)]) * x(i); // D^-1, as Eigen applies it
    for (int i = n_ - 1; i >= 0; --i) {                               // L' x = z, row by row of L'
        double t = x(i);
        for (int p = Lp[i]; p < Lp[i + 1]; ++p) t -= Lx[p] * x(Li[p]);
        x(i) = t;
    }
}

} // namespace maxload
