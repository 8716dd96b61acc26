#include "kinematics/Kinematics.h"

#include "kinematics/FramePass.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace maxload {

namespace {
std::vector<rb::FrameState<double>> frames(const RobotModel& model, const VecX& q, const VecX& qd) {
    std::vector<rb::FrameState<double>> s;
    const VecX zero = VecX::Zero(model.dof());
    rb::forwardPass<double>(model, q, qd.size() ? qd : zero, zero, Vec3::Zero(), s);
    return s;
}
} // namespace

std::vector<Eigen::Isometry3d> jointFrames(const RobotModel& model, const VecX& q) {
    const auto s = frames(model, q, VecX());
    std::vector<Eigen::Isometry3d> out(s.size(), Eigen::Isometry3d::Identity());
    for (size_t i = 0; i < s.size(); ++i) {
        out[i].linear() = s[i].R;
        out[i].translation() = s[i].p;
    }
    return out;
}

Vec3 toolPosition(const RobotModel& model, const VecX& q) {
    const auto s = frames(model, q, VecX());
    const auto& S = s[static_cast<size_t>(model.toolParent())];
    return S.p + S.R * model.toolPoint();
}

MatX toolJacobian(const RobotModel& model, const VecX& q) {
    const auto s = frames(model, q, VecX());
    const auto& St = s[static_cast<size_t>(model.toolParent())];
    const Vec3 tool = St.p + St.R * model.toolPoint();
    MatX J = MatX::Zero(3, model.dof());
    for (int k = 0; k < model.dof(); ++k) {
        if (!model.supportsTool(k)) continue;
        const auto& S = s[static_cast<size_t>(k)];
        J.col(k) =
            model.joint(k).type == JointType::Revolute ? Vec3(S.a.cross(tool - S.p)) : Vec3(S.a);
    }
    return J;
}

MatX pointJacobian(const RobotModel& model, const std::vector<Eigen::Isometry3d>& frames, int body,
                   const Vec3& point) {
    MatX J = MatX::Zero(3, model.dof());
    for (int k = body; k >= 0; k = model.joint(k).parent) {
        const Eigen::Isometry3d& F = frames[static_cast<size_t>(k)];
        const Vec3 a = F.linear() * model.joint(k).axis;
        J.col(k) =
            model.joint(k).type == JointType::Revolute ? Vec3(a.cross(point - F.translation())) : a;
    }
    return J;
}

MatX pointJacobian(const RobotModel& model, const VecX& q, int body, const Vec3& point) {
    return pointJacobian(model, jointFrames(model, q), body, point);
}

Vec3 toolJacobianDotTimesRate(const RobotModel& model, const VecX& q, const VecX& qd) {
    const auto s = frames(model, q, qd);
    const auto& S = s[static_cast<size_t>(model.toolParent())];
    const Vec3 rt = S.R * model.toolPoint();
    return S.dv + S.dw.cross(rt) + S.w.cross(S.w.cross(rt));
}

VecX redundancyValues(const RobotModel& model, const VecX& q) {
    VecX xz(static_cast<Eigen::Index>(model.redundancy().size()));
    for (size_t k = 0; k < model.redundancy().size(); ++k) {
        const auto& g = model.redundancy()[k];
        xz(static_cast<Eigen::Index>(k)) = g.offset + g.coefficients.dot(q);
    }
    return xz;
}

MatX nonholonomicJacobian(const RobotModel& model, const VecX& q) {
    const BaseDescription& base = model.base();
    MatX Jc = MatX::Zero(base.constraintCount(), model.dof());
    if (base.kind == BaseKind::DifferentialDrive) { // eq. (3): -x' sin(phi) + y' cos(phi) - d phi'
        const DifferentialDrive& w = base.drive;
        Jc(0, w.x) = -std::sin(q(w.phi));
        Jc(0, w.y) = std::cos(q(w.phi));
        Jc(0, w.phi) = -w.axleOffset;
    }
    return Jc;
}

VecX nonholonomicJacobianDotTimesRate(const RobotModel& model, const VecX& q, const VecX& qd) {
    const BaseDescription& base = model.base();
    VecX r = VecX::Zero(base.constraintCount());
    if (base.kind == BaseKind::DifferentialDrive) { // d/dt(J_c) qd = -(x' cos + y' sin) phi'
        const DifferentialDrive& w = base.drive;
        const double phi = q(w.phi);
        r(0) = -(qd(w.x) * std::cos(phi) + qd(w.y) * std::sin(phi)) * qd(w.phi);
    }
    return r;
}

MatX augmentedJacobian(const RobotModel& model, const VecX& q) {
    const int r = static_cast<int>(model.redundancy().size());
    const int c = model.base().constraintCount();
    MatX Ja(3 + r + c, model.dof());
    Ja.topRows(3) = toolJacobian(model, q);
    for (int k = 0; k < r; ++k)
        Ja.row(3 + k) = model.redundancy()[static_cast<size_t>(k)].coefficients.transpose();
    if (c > 0) Ja.bottomRows(c) = nonholonomicJacobian(model, q);
    return Ja;
}

double augmentedJacobianDeterminant(const RobotModel& model, const VecX& q) {
    return augmentedJacobian(model, q).determinant();
}

VecX resolvedRates(const RobotModel& model, const VecX& q, const Vec3& xDot, const VecX& xzDot) {
    const int c = model.base().constraintCount();
    VecX rhs(3 + xzDot.size() + c);
    rhs << xDot, xzDot, VecX::Zero(c); // the constraint rows: J_c qd = 0
    return augmentedJacobian(model, q).partialPivLu().solve(rhs);
}

VecX resolvedAccelerations(const RobotModel& model, const VecX& q, const VecX& qd,
                           const Vec3& xDdot, const VecX& xzDdot) {
    // J_z is constant (g is affine), so Jdot_a qd has the tool rows and the constraint rows.
    const int c = model.base().constraintCount();
    VecX rhs(3 + xzDdot.size() + c);
    rhs << xDdot - toolJacobianDotTimesRate(model, q, qd), xzDdot,
        -nonholonomicJacobianDotTimesRate(model, q, qd);
    return augmentedJacobian(model, q).partialPivLu().solve(rhs);
}

namespace {
/// Whether the arm alone (the base's joints held) loses the tool's motion as J_a does: the
/// smallest singular value of J restricted to the arm's joints within ten times J_a's. The
/// paper's arm singularity (the reach sin(theta1) + sin(theta1 + theta2) vanishes) is the
/// arm's; where the arm keeps its rank and J_a does not, the base's motion has become
/// dependent on the arm's (the paper's cos(theta0) = 0, a wheeled base's tool on the axle line).
bool armLosesRank(const RobotModel& model, const VecX& q, double smallestOfJa) {
    std::vector<int> arm;
    for (int i = 0; i < model.dof(); ++i)
        if (!model.base().contains(i)) arm.push_back(i);
    if (arm.size() == static_cast<size_t>(model.dof())) return true; // no base: the arm's
    if (arm.empty()) return false;
    const MatX J = toolJacobian(model, q);
    MatX Jarm(3, static_cast<Eigen::Index>(arm.size()));
    for (size_t k = 0; k < arm.size(); ++k) Jarm.col(static_cast<Eigen::Index>(k)) = J.col(arm[k]);
    // the arm's generic rank: min(3, its joints)
    const VecX s = Eigen::JacobiSVD<MatX>(Jarm).singularValues();
    return s(std::min<Eigen::Index>(3, s.size()) - 1) <= 10.0 * smallestOfJa;
}
} // namespace

SingularityDirection singularityDirection(const RobotModel& model, const VecX& q) {
    SingularityDirection d;
    const Eigen::JacobiSVD<MatX> svd(augmentedJacobian(model, q), Eigen::ComputeFullV);
    const VecX s = svd.singularValues();
    d.smallestSingularValue = s(s.size() - 1);
    d.conditionNumber = d.smallestSingularValue > 0 ? s(0) / d.smallestSingularValue : INFINITY;
    const VecX v = svd.matrixV().col(svd.matrixV().cols() - 1);
    for (int i = 0; i < v.size(); ++i)
        if (std::fabs(v(i)) >= 0.05) d.joints.push_back(i);
    std::sort(d.joints.begin(), d.joints.end(),
              [&](int a, int b) { return std::fabs(v(a)) > std::fabs(v(b)); });
    d.kind = armLosesRank(model, q, d.smallestSingularValue) ? "arm" : "base";
    if (std::none_of(d.joints.begin(), d.joints.end(),
                     [&](int i) { return model.base().contains(i); }))
        d.kind = "arm"; // the null motion leaves the base still
    d.text = "the null motion moves ";
    for (size_t k = 0; k < d.joints.size(); ++k)
        d.text += (k == 0 ? "" : (k + 1 == d.joints.size() ? " and " : ", ")) +
                  model.joint(d.joints[k]).name;
    return d;
}

IkResult inverseKinematics(const RobotModel& model, const Vec3& target, const VecX& xz,
                           const VecX& seed, int maxIterations, double tolerance) {
    IkResult res;
    res.q = seed;
    // a wheeled base: its heading held at the seed's, the one pose coordinate the task leaves
    // (the no-slip rows of J_a constrain velocities, not a pose)
    const int phi = model.base().kind == BaseKind::DifferentialDrive ? model.base().drive.phi : -1;
    const auto rows = static_cast<Eigen::Index>(3 + xz.size() + (phi >= 0 ? 1 : 0));
    auto residual = [&](const VecX& q) {
        VecX r(rows);
        r.head(3 + xz.size()) << toolPosition(model, q) - target, redundancyValues(model, q) - xz;
        if (phi >= 0) r(rows - 1) = q(phi) - seed(phi);
        return r;
    };
    VecX r = residual(res.q);
    for (res.iterations = 0; res.iterations < maxIterations; ++res.iterations) {
        res.residual = r.cwiseAbs().maxCoeff();
        if (res.residual <= tolerance) break;
        // the task rows of J_a: a position has no velocity constraint to meet
        MatX Ja(rows, model.dof());
        Ja.topRows(3 + xz.size()) = augmentedJacobian(model, res.q).topRows(3 + xz.size());
        if (phi >= 0) Ja.bottomRows(1) = MatX::Zero(1, model.dof()), Ja(rows - 1, phi) = 1.0;
        Eigen::FullPivLU<MatX> lu(Ja);
        if (!lu.isInvertible()) {
            res.message = "the point is at a singularity of J_a (J_a is singular at an IK iterate)";
            return res;
        }
        const VecX step = lu.solve(r);
        // Backtracking keeps Newton's method on the seed's branch when far from it.
        double alpha = 1.0;
        VecX trial = res.q - step;
        VecX rt = residual(trial);
        while (rt.norm() > r.norm() && alpha > 1e-4) {
            alpha *= 0.5;
            trial = res.q - alpha * step;
            rt = residual(trial);
        }
        res.q = trial;
        r = rt;
    }
    res.residual = r.cwiseAbs().maxCoeff();
    res.converged = res.residual <= std::max(tolerance, 1e-10);
    if (!res.converged && res.message.empty()) {
        const double det = augmentedJacobianDeterminant(model, res.q);
        if (std::fabs(det) < 1e-6)
            res.message =
                "the point is at a singularity of J_a (det(J_a) = " + std::to_string(det) +
                " where Newton's method stalls, residual " + std::to_string(res.residual) + ")";
        else
            res.message = "no joint values reach the point (IK residual " +
                          std::to_string(res.residual) + " m after " +
                          std::to_string(res.iterations) + " Newton steps)";
    }
    return res;
}

} // namespace maxload
