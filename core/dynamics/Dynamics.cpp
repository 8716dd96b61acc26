#include "dynamics/Dynamics.h"

#include "dynamics/RigidBodyAlgorithms.h"
#include "kinematics/Kinematics.h"

#include <Eigen/Cholesky>

namespace maxload {

VecX inverseDynamics(const RobotModel& model, const VecX& q, const VecX& qd, const VecX& qdd,
                     double loadMass) {
    return rb::inverseDynamics<double>(model, q, qd, qdd, loadMass, true);
}

VecX loadTorque(const RobotModel& model, const VecX& q, const VecX& qd, const VecX& qdd) {
    return rb::inverseDynamics<double>(model, q, qd, qdd, 1.0, true, 0.0);
}

MatX massMatrix(const RobotModel& model, const VecX& q, double loadMass) {
    const int n = model.dof();
    MatX M(n, n);
    const VecX zero = VecX::Zero(n);
    for (int k = 0; k < n; ++k)
        M.col(k) = rb::inverseDynamics<double>(model, q, zero, VecX::Unit(n, k), loadMass, false);
    return 0.5 * (M + M.transpose()); // symmetric up to rounding; make it exactly so
}

VecX biasForces(const RobotModel& model, const VecX& q, const VecX& qd, double loadMass) {
    return rb::inverseDynamics<double>(model, q, qd, VecX::Zero(model.dof()), loadMass, true);
}

VecX forwardDynamics(const RobotModel& model, const VecX& q, const VecX& qd, const VecX& tau,
                     double loadMass) {
    return massMatrix(model, q, loadMass).llt().solve(tau - biasForces(model, q, qd, loadMass));
}

double kineticEnergy(const RobotModel& model, const VecX& q, const VecX& qd, double loadMass) {
    return 0.5 * qd.dot(massMatrix(model, q, loadMass) * qd);
}

double potentialEnergy(const RobotModel& model, const VecX& q, double loadMass) {
    std::vector<rb::FrameState<double>> s;
    const VecX zero = VecX::Zero(model.dof());
    rb::forwardPass<double>(model, q, zero, zero, Vec3::Zero(), s);
    double V = 0.0;
    for (int i = 0; i < model.dof(); ++i) {
        const auto& S = s[static_cast<size_t>(i)];
        V -= model.joint(i).body.mass * model.gravity().dot(S.p + S.R * model.joint(i).body.com);
    }
    V -= loadMass * model.gravity().dot(toolPosition(model, q));
    return V;
}

StateSpaceDynamics::StateSpaceDynamics(const RobotModel& model)
    : model_(model), nf_(static_cast<int>(model.freeJoints().size())),
      np_(static_cast<int>(model.prescribedJoints().size())), free_(model.freeJoints()),
      presc_(model.prescribedJoints()) {}

VecX StateSpaceDynamics::assemble(const VecX& free, const VecX& prescribed) const {
    VecX q(model_.dof());
    for (int k = 0; k < nf_; ++k) q(free_[static_cast<size_t>(k)]) = free(k);
    for (int k = 0; k < np_; ++k) q(presc_[static_cast<size_t>(k)]) = prescribed(k);
    return q;
}

VecX StateSpaceDynamics::freePart(const VecX& full) const {
    VecX v(nf_);
    for (int k = 0; k < nf_; ++k) v(k) = full(free_[static_cast<size_t>(k)]);
    return v;
}

VecX StateSpaceDynamics::prescribedPart(const VecX& full) const {
    VecX v(np_);
    for (int k = 0; k < np_; ++k) v(k) = full(presc_[static_cast<size_t>(k)]);
    return v;
}

namespace {
MatX sub(const MatX& M, const std::vector<int>& rows, const std::vector<int>& cols) {
    MatX S(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(cols.size()));
    for (size_t r = 0; r < rows.size(); ++r)
        for (size_t c = 0; c < cols.size(); ++c)
            S(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = M(rows[r], cols[c]);
    return S;
}
VecX subv(const VecX& v, const std::vector<int>& idx) {
    VecX s(static_cast<Eigen::Index>(idx.size()));
    for (size_t r = 0; r < idx.size(); ++r) s(static_cast<Eigen::Index>(r)) = v(idx[r]);
    return s;
}
} // namespace

VecX StateSpaceDynamics::acceleration(const VecX& x, const VecX& tauFree, double loadMass,
                                      const PrescribedSample& p) const {
    return acceleration(x, tauFree, loadMass, p,
                        massMatrix(model_, assemble(x.head(nf_), p.q), loadMass));
}

VecX StateSpaceDynamics::acceleration(const VecX& x, const VecX& tauFree, double loadMass,
                                      const PrescribedSample& p, const MatX& M) const {
    const VecX q = assemble(x.head(nf_), p.q);
    const VecX qd = assemble(x.tail(nf_), p.qd);
    const VecX b = inverseDynamics(model_, q, qd, assemble(VecX::Zero(nf_), p.qdd), loadMass);
    return sub(M, free_, free_).llt().solve(tauFree - subv(b, free_));
}

MatX StateSpaceDynamics::freeBlock(const MatX& M) const {
    return sub(M, free_, free_);
}

VecX StateSpaceDynamics::jointTorques(const VecX& x, const VecX& qddFree, double loadMass,
                                      const PrescribedSample& p) const {
    return inverseDynamics(model_, assemble(x.head(nf_), p.q), assemble(x.tail(nf_), p.qd),
                           assemble(qddFree, p.qdd), loadMass);
}

StateSpaceDynamics::Linearization StateSpaceDynamics::linearize(const VecX& x, const VecX& tauFree,
                                                                double loadMass,
                                                                const PrescribedSample& p) const {
    Linearization L;
    const int n = model_.dof();
    const VecX q = assemble(x.head(nf_), p.q);
    const VecX qd = assemble(x.tail(nf_), p.qd);
    const MatX M = massMatrix(model_, q, loadMass);
    const VecX b = inverseDynamics(model_, q, qd, assemble(VecX::Zero(nf_), p.qdd), loadMass);
    const Eigen::LLT<MatX> Mff(sub(M, free_, free_));
    L.f = Mff.solve(tauFree - subv(b, free_));
    const VecX qdd = assemble(L.f, p.qdd);

    // dID/d(q_f, qd_f) at qdd = [f; qdd_p] by forward-mode automatic differentiation.
    const int nd = 2 * nf_;
    using rb::AD;
    rb::VX<AD> qa(n), qda(n), qdda(n);
    for (int i = 0; i < n; ++i) {
        qa(i) = AD(q(i), rb::Gradient::Zero(nd));
        qda(i) = AD(qd(i), rb::Gradient::Zero(nd));
        qdda(i) = AD(qdd(i), rb::Gradient::Zero(nd));
    }
    for (int k = 0; k < nf_; ++k) {
        qa(free_[static_cast<size_t>(k)]).derivatives()(k) = 1.0;
        qda(free_[static_cast<size_t>(k)]).derivatives()(nf_ + k) = 1.0;
    }
    const rb::VX<AD> ta = rb::inverseDynamics<AD>(model_, qa, qda, qdda, loadMass, true);
    MatX dIDdx(n, nd);
    VecX tauAll(n);
    for (int i = 0; i < n; ++i) {
        tauAll(i) = ta(i).value();
        dIDdx.row(i) = ta(i).derivatives().head(nd).transpose();
    }
    const VecX tauL = loadTorque(model_, q, qd, qdd);

    MatX dIDf(nf_, nd);
    for (int k = 0; k < nf_; ++k) dIDf.row(k) = dIDdx.row(free_[static_cast<size_t>(k)]);
    L.dfdx = -Mff.solve(dIDf);
    L.dfdtau = Mff.solve(MatX::Identity(nf_, nf_));
    L.dfdm = -Mff.solve(subv(tauL, free_));

    if (np_ > 0) {
        const MatX Mpf = sub(M, presc_, free_);
        L.tauP = subv(tauAll, presc_);
        MatX dIDp(np_, nd);
        for (int k = 0; k < np_; ++k) dIDp.row(k) = dIDdx.row(presc_[static_cast<size_t>(k)]);
        L.dtauPdx = dIDp + Mpf * L.dfdx;
        L.dtauPdtau = Mpf * L.dfdtau;
        L.dtauPdm = subv(tauL, presc_) + Mpf * L.dfdm;
    } else {
        L.tauP.resize(0);
        L.dtauPdx.resize(0, nd);
        L.dtauPdtau.resize(0, nf_);
        L.dtauPdm.resize(0);
    }
    return L;
}

} // namespace maxload
