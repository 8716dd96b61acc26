#include "dynamics/Dynamics.h"

#include "dynamics/ConstrainedDynamics.h"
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
    VecX unit = VecX::Zero(n);
    // column k: inverse dynamics at qd = 0, qdd = e_k, without gravity; the poses and what the
    // bodies need of them, which depend on q alone, once for all n
    std::vector<rb::FrameState<double>> s;
    rb::framePoses<double>(model, q, s);
    std::vector<rb::BodyFrame<double>> bodies;
    rb::bodyFrames<double>(model, s, loadMass, bodies);
    rb::JointWrenches<double> w;
    for (int k = 0; k < n; ++k) {
        unit(k) = 1.0;
        rb::frameMotion<double>(model, zero, unit, Vec3::Zero(), s);
        unit(k) = 0.0;
        rb::backwardPass<double>(model, s, bodies, loadMass, 1.0, nullptr, w, M.col(k));
    }
    // symmetric up to rounding; make it exactly so
    for (int c = 0; c < n; ++c)
        for (int r = 0; r < c; ++r) M(r, c) = M(c, r) = 0.5 * (M(r, c) + M(c, r));
    return M;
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
      np_(static_cast<int>(model.prescribedJoints().size())), nv_(nf_),
      wheeled_(model.base().kind == BaseKind::DifferentialDrive), free_(model.freeJoints()),
      presc_(model.prescribedJoints()) {
    if (!wheeled_) { // every joint has its motor: actuator i is joint i
        controlActuators_ = free_;
        return;
    }
    const Actuators& a = model.actuators();
    for (int k = 0; k < a.wheels; ++k) vFree_.push_back(k);
    for (size_t k = 0; k < a.joints.size(); ++k)
        (model.isPrescribed(a.joints[k]) ? vPresc_ : vFree_).push_back(a.wheels + int(k));
    nv_ = static_cast<int>(vFree_.size());
    controlActuators_ = vFree_; // nu's order is the actuators'
}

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

VecX StateSpaceDynamics::fullRates(const VecX& x, const PrescribedSample& p) const {
    VecX nu(nv_ + np_);
    for (int k = 0; k < nv_; ++k) nu(vFree_[static_cast<size_t>(k)]) = x(nf_ + k);
    for (int k = 0; k < np_; ++k) nu(vPresc_[static_cast<size_t>(k)]) = p.qd(k);
    return nu;
}

VecX StateSpaceDynamics::jointRates(const VecX& x, const PrescribedSample& p) const {
    if (!wheeled_) return assemble(x.tail(nf_), p.qd);
    return admissibleBasis(model_, assemble(x.head(nf_), p.q)) * fullRates(x, p);
}

VecX StateSpaceDynamics::stateOf(const VecX& q, const VecX& qd) const {
    VecX x(nf_ + nv_);
    if (!wheeled_)
        x << freePart(q), freePart(qd);
    else
        x << freePart(q), subv(quasiVelocities(model_, q, qd), vFree_);
    return x;
}

VecX StateSpaceDynamics::controlPart(const VecX& actuatorTorques) const {
    return subv(actuatorTorques, controlActuators_);
}

VecX StateSpaceDynamics::jointAccelerations(const VecX& x, const VecX& vDotFree,
                                            const PrescribedSample& p) const {
    if (!wheeled_) return assemble(vDotFree, p.qdd);
    const VecX q = assemble(x.head(nf_), p.q), nu = fullRates(x, p);
    VecX nuDot(nv_ + np_);
    for (int k = 0; k < nv_; ++k) nuDot(vFree_[static_cast<size_t>(k)]) = vDotFree(k);
    for (int k = 0; k < np_; ++k) nuDot(vPresc_[static_cast<size_t>(k)]) = p.qdd(k);
    return admissibleBasis(model_, q) * nuDot + admissibleBasisRate(model_, q, nu);
}

MatX StateSpaceDynamics::accelerationMap(const VecX& x, const PrescribedSample& p) const {
    MatX Q = MatX::Zero(model_.dof(), nv_);
    if (!wheeled_) {
        for (int k = 0; k < nf_; ++k) Q(free_[static_cast<size_t>(k)], k) = 1.0;
        return Q;
    }
    const MatX S = admissibleBasis(model_, assemble(x.head(nf_), p.q));
    for (int k = 0; k < nv_; ++k) Q.col(k) = S.col(vFree_[static_cast<size_t>(k)]);
    return Q;
}

MatX StateSpaceDynamics::positionRateMap(const VecX& x, const PrescribedSample& p) const {
    if (!wheeled_) return MatX::Identity(nf_, nf_);
    return sub(admissibleBasis(model_, assemble(x.head(nf_), p.q)), free_, vFree_);
}

MatX StateSpaceDynamics::controlMassMatrix(const VecX& x, double loadMass,
                                           const PrescribedSample& p) const {
    const VecX q = assemble(x.head(nf_), p.q);
    if (!wheeled_) return freeBlock(massMatrix(model_, q, loadMass));
    return sub(reducedMassMatrix(model_, q, loadMass), vFree_, vFree_);
}

VecX StateSpaceDynamics::positionRate(const VecX& x, const PrescribedSample& p) const {
    return wheeled_ ? freePart(jointRates(x, p)) : VecX(x.tail(nf_));
}

VecX StateSpaceDynamics::acceleration(const VecX& x, const VecX& tauFree, double loadMass,
                                      const PrescribedSample& p) const {
    if (wheeled_) return acceleration(x, tauFree, loadMass, p, MatX());
    return acceleration(x, tauFree, loadMass, p,
                        massMatrix(model_, assemble(x.head(nf_), p.q), loadMass));
}

VecX StateSpaceDynamics::acceleration(const VecX& x, const VecX& tauFree, double loadMass,
                                      const PrescribedSample& p, const MatX& M) const {
    if (wheeled_) { // the reduced form: M_r,ff v_f' = u_f - RID_f(q, nu, [0; qdd_p])
        const VecX q = assemble(x.head(nf_), p.q), nu = fullRates(x, p);
        VecX nuDot = VecX::Zero(nu.size());
        for (int k = 0; k < np_; ++k) nuDot(vPresc_[static_cast<size_t>(k)]) = p.qdd(k);
        const VecX b = reducedInverseDynamics(model_, q, nu, nuDot, loadMass);
        return sub(reducedMassMatrix(model_, q, loadMass), vFree_, vFree_)
            .llt()
            .solve(tauFree - subv(b, vFree_));
    }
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
    if (wheeled_) {
        VecX nuDot(nv_ + np_);
        for (int k = 0; k < nv_; ++k) nuDot(vFree_[static_cast<size_t>(k)]) = qddFree(k);
        for (int k = 0; k < np_; ++k) nuDot(vPresc_[static_cast<size_t>(k)]) = p.qdd(k);
        return reducedInverseDynamics(model_, assemble(x.head(nf_), p.q), fullRates(x, p), nuDot,
                                      loadMass);
    }
    return inverseDynamics(model_, assemble(x.head(nf_), p.q), assemble(x.tail(nf_), p.qd),
                           assemble(qddFree, p.qdd), loadMass);
}

StateSpaceDynamics::Linearization StateSpaceDynamics::linearize(const VecX& x, const VecX& tauFree,
                                                                double loadMass,
                                                                const PrescribedSample& p) const {
    if (wheeled_) return linearizeWheeled(x, tauFree, loadMass, p);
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
    MatX dIDdx(n, nd);
    VecX tauAll(n);
    rb::withGradient(nd, [&](auto gradient) {
        using G = decltype(gradient);
        using AD = Eigen::AutoDiffScalar<G>;
        rb::VX<AD> qa(n), qda(n), qdda(n);
        for (int i = 0; i < n; ++i) {
            qa(i) = AD(q(i), G::Zero(nd));
            qda(i) = AD(qd(i), G::Zero(nd));
            qdda(i) = AD(qdd(i), G::Zero(nd));
        }
        for (int k = 0; k < nf_; ++k) {
            qa(free_[static_cast<size_t>(k)]).derivatives()(k) = 1.0;
            qda(free_[static_cast<size_t>(k)]).derivatives()(nf_ + k) = 1.0;
        }
        const rb::VX<AD> ta = rb::inverseDynamics<AD>(model_, qa, qda, qdda, loadMass, true);
        for (int i = 0; i < n; ++i) {
            tauAll(i) = ta(i).value();
            dIDdx.row(i) = ta(i).derivatives().head(nd).transpose();
        }
    });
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

// The reduced form differentiated like eq. (10)'s: RID(q, nu, [f; qdd_p]) = u_f gives
// df/dX = -M_r,ff^-1 dRID_f/dX, df/du = M_r,ff^-1, df/dm_L = -M_r,ff^-1 dRID_f/dm_L; and
// q_f' = (S nu)_f differentiated through S(phi).
StateSpaceDynamics::Linearization
StateSpaceDynamics::linearizeWheeled(const VecX& x, const VecX& tauFree, double loadMass,
                                     const PrescribedSample& p) const {
    Linearization L;
    const int nx = nf_ + nv_;
    const VecX q = assemble(x.head(nf_), p.q), nu = fullRates(x, p);
    const MatX Mr = reducedMassMatrix(model_, q, loadMass);
    const Eigen::LLT<MatX> Mff(sub(Mr, vFree_, vFree_));
    L.f = acceleration(x, tauFree, loadMass, p, MatX());
    VecX nuDot(nv_ + np_);
    for (int k = 0; k < nv_; ++k) nuDot(vFree_[static_cast<size_t>(k)]) = L.f(k);
    for (int k = 0; k < np_; ++k) nuDot(vPresc_[static_cast<size_t>(k)]) = p.qdd(k);
    const ReducedInverseDynamics R =
        reducedInverseDynamicsWithDerivatives(model_, q, nu, nuDot, loadMass);
    // dRID/dX: the free joints' columns of d/dq, the free velocities' of d/dnu
    MatX dRdx(nv_ + np_, nx);
    for (int k = 0; k < nf_; ++k) dRdx.col(k) = R.dudq.col(free_[static_cast<size_t>(k)]);
    for (int k = 0; k < nv_; ++k) dRdx.col(nf_ + k) = R.dudnu.col(vFree_[static_cast<size_t>(k)]);
    MatX dRf(nv_, nx);
    for (int k = 0; k < nv_; ++k) dRf.row(k) = dRdx.row(vFree_[static_cast<size_t>(k)]);
    L.dfdx = -Mff.solve(dRf);
    L.dfdtau = Mff.solve(MatX::Identity(nv_, nv_));
    L.dfdm = -Mff.solve(subv(R.dudm, vFree_));
    L.tauP = subv(R.u, vPresc_);
    L.dtauPdx.resize(np_, nx), L.dtauPdtau.resize(np_, nv_), L.dtauPdm.resize(np_);
    if (np_ > 0) {
        const MatX Mpf = sub(Mr, vPresc_, vFree_);
        for (int k = 0; k < np_; ++k) L.dtauPdx.row(k) = dRdx.row(vPresc_[static_cast<size_t>(k)]);
        L.dtauPdx += Mpf * L.dfdx;
        L.dtauPdtau = Mpf * L.dfdtau;
        L.dtauPdm = subv(R.dudm, vPresc_) + Mpf * L.dfdm;
    }
    // q_f' = (S(q) nu)_f: S depends on phi (a free joint: the base's pose is never prescribed)
    const MatX S = admissibleBasis(model_, q);
    L.qdot = freePart(S * nu);
    L.dqdotdx = MatX::Zero(nf_, nx);
    const VecX dSnu = admissibleBasisByHeading(model_, q) * nu; // d(S nu)/dphi
    const int phi = model_.base().drive.phi;
    for (int k = 0; k < nf_; ++k)
        if (free_[static_cast<size_t>(k)] == phi) L.dqdotdx.col(k) = freePart(dSnu);
    for (int k = 0; k < nv_; ++k)
        L.dqdotdx.col(nf_ + k) = freePart(S.col(vFree_[static_cast<size_t>(k)]));
    return L;
}

} // namespace maxload
