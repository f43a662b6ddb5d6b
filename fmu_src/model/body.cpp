#include "body.hpp"

#include "consistent_mass.hpp"
#include "constants.hpp"
#include "rotation.hpp"

#include <cmath>
#include <stdexcept>

namespace orbiflex {

namespace {
constexpr int kBeamNodes = 64;   // Gauss points along a beam or plate length
constexpr int kPlateWidthNodesPerMode = 12;

// An entry a_rs of a Gram matrix (a_rs = ∫ f_r f_s) at most this fraction of its Cauchy-Schwarz bound
// sqrt(a_rr a_ss) is the quadrature's round-off of an integral that vanishes.
constexpr double kRoundOff = 1e-12;
bool roundOff(double value, double diagonalR, double diagonalS) {
  return std::abs(value) <= kRoundOff * std::sqrt(std::abs(diagonalR * diagonalS));
}
// Round-off set to zero in a Gram matrix (modal mass, K or one of its curvature parts) ...
void zeroGramRoundOff(Eigen::MatrixXd& gram) {
  for (int s = 0; s < gram.cols(); ++s)
    for (int r = 0; r < gram.rows(); ++r)
      if (roundOff(gram(r, s), gram(r, r), gram(s, s))) gram(r, s) = 0.0;
}
// ... and entry by entry in the 3 x 3 blocks ∫ Phi_r Phi_s^T dm of ns shapes (row-major (r, s)), entry
// (a, b) bounded by the (a, a) of (r, r) and the (b, b) of (s, s).
void zeroGramRoundOff(std::vector<Eigen::Matrix3d>& blocks, int ns) {
  for (int r = 0; r < ns; ++r)
    for (int s = 0; s < ns; ++s)
      for (int b = 0; b < 3; ++b)
        for (int a = 0; a < 3; ++a)
          if (roundOff(blocks[r * ns + s](a, b), blocks[r * ns + r](a, a), blocks[s * ns + s](b, b)))
            blocks[r * ns + s](a, b) = 0.0;
}
}  // namespace

void gaussLegendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.resize(n);
  w.resize(n);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(kPi * (i + 0.75) / (n + 0.5));
    // Legendre P_n(z) and P_n'(z) by the three-term recurrence.
    auto legendre = [n](double z, double& dp) {
      double p0 = 1, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1);
      return p1;
    };
    double dp = 0;
    for (int it = 0; it < 100; ++it) {
      const double dz = legendre(z, dp) / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    legendre(z, dp);
    x[i] = 0.5 * (1 - z);
    w[i] = 1.0 / ((1 - z * z) * dp * dp);  // 2/((1-z^2) P'^2) scaled to [0, 1]
  }
}

BodyModel::BodyModel(const BodySpec& spec, bool central, bool thermal, bool stressFree)
    : kind_(spec.kind), central_(central), length_(spec.length), width_(spec.width), damping_(spec.damping) {
  fixed_.mass = spec.mass;
  deploying_ = spec.deploy.active;
  if (deploying_) {
    deployFrom_ = spec.deploy.fromLength;
    SlewSpec profile;
    profile.active = true;
    profile.linear = !spec.deploy.smooth;
    profile.angle = spec.deploy.toLength - spec.deploy.fromLength;
    profile.duration = spec.deploy.duration;
    profile.start = spec.deploy.start;
    deployProfile_ = SlewProfile(profile);
  }
  modesS_ = spec.modesS;
  modesT_ = spec.modesT;
  n_ = spec.modeCount();
  if (thermal) {
    nt_ = kind_ == BodyKind::Beam ? 2 : 1;
    thermalLength_ = spec.thermalLength;
  }
  // x-functions: cantilever for appendages (Eq. 2.22/2.26), free-free for B_c (Eq. 2.21).
  for (int s = 1; s <= modesS_ && spec.flexible(); ++s)
    xFunctions_.push_back(central_ ? BeamFunction::freeFree(s) : BeamFunction::cantilever(s));
  // Plate y-functions: psi_1 = 1, then Warburton's free-free functions (Eq. 2.27).
  for (int t = 1; t <= modesT_ && kind_ == BodyKind::Plate; ++t)
    yFunctions_.push_back(t == 1 ? BeamFunction::constant() : BeamFunction::freeFree(t - 1));

  switch (kind_) {
    case BodyKind::Beam: addBeamNodes(spec, stressFree); break;
    case BodyKind::Plate: addPlateNodes(spec, stressFree); break;
    case BodyKind::Modal: addModalNodes(spec); break;
    default: addRigidNodes(spec); break;
  }
  if (fe_.consistent()) rotatedModes_ = consistentIntegrals(fe_, fixed_);
  else formIntegrals();
  if (kind_ == BodyKind::Modal) formModalStiffness();
  zeroRoundOff(fixed_);
  tipShape_ = displacementShape(tipPoint());
  originShape_ = displacementShape(Eigen::Vector3d::Zero());

  // Modal damping: c_rr = 2 zeta sqrt(k_rr m_rr) on the diagonal.
  fixed_.C = Eigen::MatrixXd::Zero(n_, n_);
  for (int r = 0; r < n_; ++r) {
    const double zeta = kind_ == BodyKind::Modal ? fe_.damping[r] : damping_;
    fixed_.C(r, r) = 2.0 * zeta * std::sqrt(fixed_.K(r, r) * fixed_.modalMass(r, r));
  }
  if (deploying_) {
    formDeploymentMoments();
    integralsAt(deployFrom_, fixed_);
  }
  formCouplings(fixed_);
}

namespace {

// The four couplings of ShapeIntegrals and the value of a term (column r, target, source s) of each.
enum class Coupling { Q, Spin, K, Mass };
constexpr Coupling kCouplings[] = {Coupling::Q, Coupling::Spin, Coupling::K, Coupling::Mass};

ModeCoupling& couplingOf(ShapeIntegrals& I, Coupling c) {
  switch (c) {
    case Coupling::Q: return I.QTerms;
    case Coupling::Spin: return I.spinTerms;
    case Coupling::K: return I.KTerms;
    default: return I.massTerms;
  }
}

int targetCount(Coupling c) { return c == Coupling::Q ? 9 : c == Coupling::Spin ? 3 : 1; }

double couplingValue(const ShapeIntegrals& I, Coupling c, int nz, int r, int target, int s) {
  switch (c) {
    case Coupling::Q: return I.Q[r * nz + s].data()[target];
    case Coupling::Spin: return axial<double>(I.Q[s * nz + r])(target);  // ∫ Phi_r x Phi_s dm
    case Coupling::K: return I.K(r, s);
    default: return I.modalMass(r, s);
  }
}

}  // namespace

// The couplings' terms, column by column and within a column by source, then target, with
// the values of I. A term is left out where the integral is zero: for a deploying body,
// zero at every length (its Q = m_d(l) mPhiPhi, the modal mass Q's trace, the modal block
// of K sums Kxx, Kmix and Kyy times powers of l).
void BodyModel::formCouplings(ShapeIntegrals& I) const {
  const int nz = shapeCount();
  I.P0T.resize(nz);
  for (int r = 0; r < nz; ++r) I.P0T[r] = I.P0[r].transpose();
  auto kept = [&](Coupling c, int r, int target, int s) {
    if (!deploying_) return couplingValue(I, c, nz, r, target, s) != 0.0;
    const Eigen::Matrix3d& moment = mPhiPhi_[r * nz + s];
    switch (c) {
      case Coupling::Q: return moment.data()[target] != 0.0;
      case Coupling::Spin: return axial<double>(mPhiPhi_[s * nz + r])(target) != 0.0;
      case Coupling::K:
        return r < n_ && s < n_ ? Kxx_(r, s) != 0.0 || Kmix_(r, s) != 0.0 || Kyy_(r, s) != 0.0 : I.K(r, s) != 0.0;
      default: return (moment.array() != 0.0).any();
    }
  };
  for (Coupling c : kCouplings) {
    ModeCoupling& coupling = couplingOf(I, c);
    coupling.terms.clear();
    coupling.start.assign(1, 0);
    for (int r = 0; r < nz; ++r) {
      for (int s = 0; s < nz; ++s)
        for (int target = 0; target < targetCount(c); ++target)
          if (kept(c, r, target, s)) coupling.terms.push_back({target, s, couplingValue(I, c, nz, r, target, s)});
      coupling.start.push_back(static_cast<int>(coupling.terms.size()));
    }
  }
}

// The values of the same terms from I (a deploying body at another length).
void BodyModel::updateCouplings(ShapeIntegrals& I) const {
  const int nz = shapeCount();
  for (std::size_t r = 0; r < I.P0T.size(); ++r) I.P0T[r] = I.P0[r].transpose();  // sized by formCouplings
  for (Coupling c : kCouplings) {
    ModeCoupling& coupling = couplingOf(I, c);
    for (int r = 0; r + 1 < static_cast<int>(coupling.start.size()); ++r)
      for (int k = coupling.start[r]; k < coupling.start[r + 1]; ++k) {
        ModeCoupling::Term& t = coupling.terms[k];
        t.value = couplingValue(I, c, nz, r, t.target, t.source);
      }
  }
}

Eigen::Matrix3Xd BodyModel::deploymentShapes(double x, double y) const {
  Eigen::Matrix3Xd phi = Eigen::Matrix3Xd::Zero(3, shapeCount());
  const int e = deployFirstColumn();
  phi(0, e) = 1.0;
  for (int s = 0; s < modesS_; ++s) {
    const BeamFunction& f = xFunctions_[s];
    const double g = (1 - x) * f(x, 1), h = (1 - x) * (1 - x) * f(x, 2) - 2 * (1 - x) * f(x, 1);
    if (kind_ == BodyKind::Beam) {
      phi(1, e + 1 + s) = phi(2, e + 1 + modesS_ + s) = g;
      phi(1, e + 1 + n_ + s) = phi(2, e + 1 + n_ + modesS_ + s) = h;
    } else {
      for (int t = 0; t < modesT_; ++t) {
        const double across = yFunctions_[t](zeta(y));
        phi(2, e + 1 + s * modesT_ + t) = g * across;
        phi(2, e + 1 + n_ + s * modesT_ + t) = h * across;
      }
    }
  }
  return phi;
}

void BodyModel::formDeploymentMoments() {
  const int ns = shapeCount();
  mPhi_ = mPhiXi_ = mPhiY_ = Eigen::Matrix3Xd::Zero(3, ns);
  mPhiPhi_.assign(ns * ns, Eigen::Matrix3d::Zero());
  for (std::size_t i = 0; i < nodeMass_.size(); ++i) {
    const double w = nodeMass_[i] / fixed_.mass, x = nodePos_[i](0) / length_, y = nodePos_[i](1);
    Eigen::Matrix3Xd phi = deploymentShapes(x, y);
    phi.leftCols(n_) = nodeShape_[i].leftCols(n_);
    mXi_ += w * x;
    mY_ += w * y;
    mXi2_ += w * x * x;
    mXiY_ += w * x * y;
    mY2_ += w * y * y;
    mPhi_ += w * phi;
    mPhiXi_ += w * x * phi;
    mPhiY_ += w * y * phi;
    for (int r = 0; r < ns; ++r)
      for (int s = 0; s < ns; ++s) mPhiPhi_[r * ns + s] += w * phi.col(r) * phi.col(s).transpose();
  }
  // Round-off of vanishing integrals (zeroRoundOff): of ∫ Phi_r Phi_s^T and of K's curvature parts; the mixed
  // part's where K itself (at full length, zeroRoundOff'ed) and the other two parts have none.
  zeroGramRoundOff(mPhiPhi_, ns);
  zeroGramRoundOff(Kxx_);
  zeroGramRoundOff(Kyy_);
  for (int s = 0; s < n_; ++s)
    for (int r = 0; r < n_; ++r)
      if (fixed_.K(r, s) == 0.0 && Kxx_(r, s) == 0.0 && Kyy_(r, s) == 0.0) Kmix_(r, s) = 0.0;
}

// The deployed part is the body's material over [0, l] at its full-length
// line density; the rest is stowed along the root line x = 0 (a plate's across
// its width), where it enters the deployed part, so the mass is constant.
void BodyModel::integralsAt(double l, ShapeIntegrals& out) const {
  const int ns = shapeCount();
  const double md = lineDensity() * l;
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), ey = Eigen::Vector3d::UnitY();
  out.mass = fixed_.mass;
  out.S0 = md * l * mXi_ * ex + fixed_.mass * mY_ * ey;
  out.N0 = md * (l * l * mXi2_ * ex * ex.transpose() + l * mXiY_ * (ex * ey.transpose() + ey * ex.transpose())) +
           fixed_.mass * mY2_ * ey * ey.transpose();
  out.S1 = md * mPhi_;
  for (int c = 0; c < ns; ++c) out.P0[c] = md * (l * mPhiXi_.col(c) * ex.transpose() + mPhiY_.col(c) * ey.transpose());
  for (int c = 0; c < ns * ns; ++c) out.Q[c] = md * mPhiPhi_[c];
  for (int r = 0; r < ns; ++r)
    for (int s = 0; s < ns; ++s) out.modalMass(r, s) = out.Q[r * ns + s].trace();
  // Constant rigidity: the terms of Eq. (2.40) scale as l^-3 (x-curvature), l^-1 (mixed) and l (y-curvature).
  const double ratio = length_ / l;
  out.K.topLeftCorner(n_, n_) = ratio * ratio * ratio * Kxx_ + ratio * Kmix_ + Kyy_ / ratio;
  for (int r = 0; r < n_; ++r) out.C(r, r) = 2.0 * damping_ * std::sqrt(out.K(r, r) * out.modalMass(r, r));
  updateCouplings(out);
}

void BodyModel::addBeamNodes(const BodySpec& spec, bool stressFree) {
  std::vector<double> gx, gw;
  gaussLegendre(kBeamNodes, gx, gw);
  const double l = length_;
  const double beta1 = xFunctions_[0].beta();
  // First-mode frequency -> EI: omega_1 = beta_1^2 sqrt(EI / (m l^3)).
  const double omega1 = 2 * kPi * spec.frequency;
  const double EIfromFrequency = omega1 * omega1 * mass() * l * l * l / std::pow(beta1, 4);
  const double EIy = spec.stiffnessFromFrequency ? EIfromFrequency : spec.EI_y;
  const double EIz = spec.stiffnessFromFrequency ? EIfromFrequency : spec.EI_z;
  const int m = modesS_, ns = shapeCount();
  Eigen::MatrixXd& K = fixed_.K;
  K = Eigen::MatrixXd::Zero(ns, ns);
  Eigen::VectorXd v2(ns), w2(ns);  // curvatures d2v/dx2, d2w/dx2 per unit shape amplitude
  for (int i = 0; i < kBeamNodes; ++i) {
    const double x = central_ ? (gx[i] - 0.5) * l : gx[i] * l;
    nodeMass_.push_back(mass() * gw[i]);
    nodePos_.emplace_back(x, 0, 0);
    nodeShape_.push_back(displacementShape(nodePos_.back()));
    v2.setZero();
    w2.setZero();
    for (int r = 0; r < m; ++r) v2(r) = w2(m + r) = xFunctions_[r](gx[i], 2) / (l * l);
    if (nt_ && !stressFree) v2(n_) = w2(n_ + 1) = 1.0;  // tau'' = 1 for tau = x^2/2
    // Eq. (2.40): U = 1/2 ∫ (EI_z (v'' + tau_y'')^2 + EI_y (w'' + tau_z'')^2) dx.
    K.noalias() += gw[i] * l * (EIz * v2 * v2.transpose() + EIy * w2 * w2.transpose());
  }
  Kxx_ = K.topLeftCorner(n_, n_);  // all of a beam's curvature is along x
  Kmix_ = Kyy_ = Eigen::MatrixXd::Zero(n_, n_);
}

void BodyModel::addPlateNodes(const BodySpec& spec, bool stressFree) {
  std::vector<double> gx, gwx, gy, gwy;
  gaussLegendre(kBeamNodes, gx, gwx);
  gaussLegendre(kPlateWidthNodesPerMode * modesT_, gy, gwy);
  const double l = length_, w = width_, nu = spec.poisson;
  const double beta1 = xFunctions_[0].beta();
  // First (beam-like) mode: omega_1 = beta_1^2 / l^2 sqrt(D / (m / (l w))).
  const double omega1 = 2 * kPi * spec.frequency;
  const double D = spec.stiffnessFromFrequency ? omega1 * omega1 * mass() * l * l * l / (w * std::pow(beta1, 4)) : spec.D;
  const int ns = shapeCount();
  Kxx_ = Kmix_ = Kyy_ = Eigen::MatrixXd::Zero(ns, ns);
  Eigen::VectorXd wxx = Eigen::VectorXd::Zero(ns), wyy = Eigen::VectorXd::Zero(ns), wxy = Eigen::VectorXd::Zero(ns);
  for (int i = 0; i < kBeamNodes; ++i)
    for (int j = 0; j < static_cast<int>(gy.size()); ++j) {
      const double x = central_ ? (gx[i] - 0.5) * l : gx[i] * l;
      const double y = (gy[j] - 0.5) * w;
      const double dA = gwx[i] * gwy[j] * l * w;
      nodeMass_.push_back(mass() * gwx[i] * gwy[j]);
      nodePos_.emplace_back(x, y, 0);
      nodeShape_.push_back(displacementShape(nodePos_.back()));
      for (int s = 0; s < modesS_; ++s)
        for (int t = 0; t < modesT_; ++t) {
          const int k = s * modesT_ + t;
          const BeamFunction& fx = xFunctions_[s];
          const BeamFunction& fy = yFunctions_[t];
          wxx(k) = fx(gx[i], 2) * fy(gy[j]) / (l * l);
          wyy(k) = fx(gx[i]) * fy(gy[j], 2) / (w * w);
          wxy(k) = fx(gx[i], 1) * fy(gy[j], 1) / (l * w);
        }
      if (nt_) {  // tau = x^2/2: w_xx = 1, w_yy = w_xy = 0
        wxx(n_) = stressFree ? 0.0 : 1.0;
        wyy(n_) = wxy(n_) = 0.0;
      }
      // Eq. (2.40), plate: D/2 ∫ [wxx^2 + 2 nu wxx wyy + wyy^2 + 2 (1 - nu) wxy^2] dA.
      Kxx_.noalias() += D * dA * wxx * wxx.transpose();
      Kmix_.noalias() += D * dA * (nu * (wxx * wyy.transpose() + wyy * wxx.transpose()) + 2 * (1 - nu) * wxy * wxy.transpose());
      Kyy_.noalias() += D * dA * wyy * wyy.transpose();
    }
  fixed_.K = Kxx_ + Kmix_ + Kyy_;
  Kxx_ = Kxx_.topLeftCorner(n_, n_).eval();  // the parts that scale with a deploying length
  Kmix_ = Kmix_.topLeftCorner(n_, n_).eval();
  Kyy_ = Kyy_.topLeftCorner(n_, n_).eval();
}

void BodyModel::addRigidNodes(const BodySpec& spec) {
  if (kind_ == BodyKind::PointMass) {
    nodeMass_.push_back(mass());
    nodePos_.push_back(Eigen::Vector3d::Zero());
    nodeShape_.emplace_back(3, 0);
    fixed_.K.resize(0, 0);
    return;
  }
  // Six points of mass m/6 at cm ± sqrt(3 n_i / m) e_i reproduce the second
  // moments N = ∫ rho rho^T dm = tr(I)/2 E - I of the inertia tensor exactly.
  const Eigen::Matrix3d Ncm = 0.5 * spec.inertia.trace() * Eigen::Matrix3d::Identity() - spec.inertia;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(Ncm);
  for (int i = 0; i < 3; ++i) {
    const double a = std::sqrt(std::max(0.0, 3.0 * eig.eigenvalues()(i) / mass()));
    for (double sign : {1.0, -1.0}) {
      nodeMass_.push_back(mass() / 6.0);
      nodePos_.push_back(spec.cm + sign * a * eig.eigenvectors().col(i));
      nodeShape_.emplace_back(3, 0);
    }
  }
  fixed_.K.resize(0, 0);
}

// FE nodes as material points. A node's rotary inertia J (about the node) is
// carried by points at d = ±a e_k along the eigenvectors e_k of its second
// moment N = tr(J)/2 E - J = Σ λ_k e_k e_k^T, with weights λ_k / (2 a^2), the
// node keeping m - Σ λ_k / a^2 (a^2 = tr N / m, so that the node keeps none when
// m > 0). Such a point moves by the node's translation plus its small rotation
// θ × d, so every integral holds the rotary terms exactly, second order included:
//   ∫ρρ^T += N,  ∫Φ_r ρ^T += [θ_r]× N,  ∫Φ_r Φ_s^T += [θ_r]× N [θ_s]×^T
// (the last one's trace is θ_r^T J θ_s, the rotary modal mass). The modal
// stiffness is k_r = ω_r² m_rr (formModalStiffness). With a consistent mass
// matrix there are no material points: consistent_mass.hpp forms the integrals.
void BodyModel::addModalNodes(const BodySpec& spec) {
  fe_ = spec.modal;
  if (fe_.consistent()) return;  // no material points: the integrals come from the mass matrix
  for (std::size_t i = 0; i < fe_.nodes.size(); ++i) {
    const Eigen::Vector3d& rho = fe_.nodes[i];
    const Eigen::Matrix3Xd phi = fe_.shapes[i].topRows<3>(), theta = fe_.shapes[i].bottomRows<3>();
    const double m = fe_.mass[i];
    double centre = m;
    if (!fe_.inertia.empty()) {
      const Eigen::Matrix3d& J = fe_.inertia[i];
      const Eigen::Matrix3d N = 0.5 * J.trace() * Eigen::Matrix3d::Identity() - J;
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(N);
      const bool carried = m > 0 && N.trace() > 0;  // the points carry the node's whole mass
      const double a2 = carried ? N.trace() / m : 1.0, a = std::sqrt(a2);
      for (int k = 0; k < 3; ++k) {
        const double lambda = eig.eigenvalues()(k);
        if (lambda == 0.0) continue;
        for (double sign : {1.0, -1.0}) {
          const Eigen::Vector3d d = sign * a * eig.eigenvectors().col(k);
          nodeMass_.push_back(0.5 * lambda / a2);
          nodePos_.push_back(rho + d);
          Eigen::Matrix3Xd shape = phi;
          for (int r = 0; r < n_; ++r) shape.col(r) += theta.col(r).cross(d);
          nodeShape_.push_back(shape);
        }
        centre -= lambda / a2;
      }
      if (carried) centre = 0.0;  // m - Σ λ_k m / tr N, exactly
    }
    if (centre == 0.0) continue;
    nodeMass_.push_back(centre);
    nodePos_.push_back(rho);
    nodeShape_.push_back(phi);
  }
  fixed_.mass = 0;
  for (double m : nodeMass_) fixed_.mass += m;
}

void BodyModel::formIntegrals() {
  const int ns = shapeCount();
  ShapeIntegrals& I = fixed_;
  I.S0.setZero();
  I.S1 = Eigen::Matrix3Xd::Zero(3, ns);
  I.N0.setZero();
  I.P0.assign(ns, Eigen::Matrix3d::Zero());
  I.Q.assign(ns * ns, Eigen::Matrix3d::Zero());
  for (std::size_t i = 0; i < nodeMass_.size(); ++i) {
    const double m = nodeMass_[i];
    const Eigen::Vector3d& rho = nodePos_[i];
    const Eigen::Matrix3Xd& phi = nodeShape_[i];
    I.S0 += m * rho;
    I.S1 += m * phi;
    I.N0 += m * rho * rho.transpose();
    for (int r = 0; r < ns; ++r) {
      I.P0[r] += m * phi.col(r) * rho.transpose();
      for (int s = 0; s < ns; ++s) I.Q[r * ns + s] += m * phi.col(r) * phi.col(s).transpose();
    }
  }
  I.modalMass.resize(ns, ns);
  for (int r = 0; r < ns; ++r)
    for (int s = 0; s < ns; ++s) I.modalMass(r, s) = Q(r, s).trace();
}

// The integrals of orthogonal shapes vanish (∫ Phi_r Phi_s^T dm, the modal mass and K off the
// diagonal of a uniform beam's or plate's modes, or of FE modes), but the quadrature leaves
// round-off: at most 1.1e-15 of the Cauchy-Schwarz bound on the shipped configurations, chan_mss
// with 4 modes, a 7 x 4 hub and the test trees (general, deploying), whose other entries are at least
// 4.7e-2 of it. Those entries are set to zero, so the
// couplings (formCouplings) hold only the integrals that do not vanish; a deploying body's moments
// likewise (formDeploymentMoments), so that its integrals at full length are these.
void BodyModel::zeroRoundOff(ShapeIntegrals& I) const {
  zeroGramRoundOff(I.Q, shapeCount());
  zeroGramRoundOff(I.modalMass);
  zeroGramRoundOff(I.K);
}

// A modal body's stiffness k_r = ω_r² m_rr (the file's constrained modes are mass-orthogonal).
void BodyModel::formModalStiffness() {
  const int ns = shapeCount();
  fixed_.K = Eigen::MatrixXd::Zero(ns, ns);
  for (int r = 0; r < ns; ++r) {
    const double omega = 2 * kPi * fe_.frequency[r];
    fixed_.K(r, r) = omega * omega * fixed_.modalMass(r, r);
  }
}

namespace {
// The FE node at p (a modal body's shapes exist only at its nodes).
int feNode(const ModalData& fe, const Eigen::Vector3d& p) {
  const int i = fe.nodeAt(p);
  if (i < 0) throw std::invalid_argument("a point of a modal body must be one of its nodes");
  return i;
}
}  // namespace

Eigen::Matrix3Xd BodyModel::displacementShape(const Eigen::Vector3d& p) const {
  if (kind_ == BodyKind::Modal) return fe_.shapes[feNode(fe_, p)].topRows<3>();
  Eigen::Matrix3Xd phi = Eigen::Matrix3Xd::Zero(3, shapeCount());
  const double tau = 0.5 * thermalCoordinate(p(0)) * thermalCoordinate(p(0));
  for (int r = 0; r < nt_; ++r) phi(thermalAxis(r), n_ + r) = tau;
  if (kind_ == BodyKind::Beam) {
    for (int r = 0; r < modesS_; ++r) {
      const double v = xFunctions_[r](xi(p(0)));
      phi(1, r) = v;            // P_r: bending along local Y
      phi(2, modesS_ + r) = v;  // Q_r: bending along local Z
    }
  } else if (kind_ == BodyKind::Plate) {
    for (int s = 0; s < modesS_; ++s)
      for (int t = 0; t < modesT_; ++t) phi(2, s * modesT_ + t) = xFunctions_[s](xi(p(0))) * yFunctions_[t](zeta(p(1)));
  }
  return phi;
}

Eigen::Matrix3Xd BodyModel::rotationShape(const Eigen::Vector3d& p) const {
  // A modal body: the node's small rotations, the role of Eq. (2.31b, c).
  if (kind_ == BodyKind::Modal) return fe_.shapes[feNode(fe_, p)].bottomRows<3>();
  Eigen::Matrix3Xd th = Eigen::Matrix3Xd::Zero(3, shapeCount());
  // Eq. (2.31b): the thermal slope x/l* turns a child about Z (tau_y) and -Y (tau_z).
  for (int r = 0; r < nt_; ++r) th(thermalAxis(r) == 1 ? 2 : 1, n_ + r) = thermalAxis(r) == 1 ? p(0) : -p(0);
  if (kind_ == BodyKind::Beam) {
    for (int r = 0; r < modesS_; ++r) {
      const double slope = xFunctions_[r](xi(p(0)), 1) / length_;
      th(2, r) = slope;             // Eq. (2.31b): theta_z = +dv/dx
      th(1, modesS_ + r) = -slope;  //              theta_y = -dw/dx
    }
  } else if (kind_ == BodyKind::Plate) {
    for (int s = 0; s < modesS_; ++s)
      for (int t = 0; t < modesT_; ++t) {
        const BeamFunction& fx = xFunctions_[s];
        const BeamFunction& fy = yFunctions_[t];
        const int k = s * modesT_ + t;
        th(0, k) = fx(xi(p(0))) * fy(zeta(p(1)), 1) / width_;    // Eq. (2.31c): theta_x = +dw/dy
        th(1, k) = -fx(xi(p(0)), 1) / length_ * fy(zeta(p(1)));  //              theta_y = -dw/dx
      }
  }
  return th;
}

Eigen::Vector3d BodyModel::tipPoint() const {
  if (kind_ == BodyKind::Modal) {  // the node farthest from the root
    Eigen::Vector3d far = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& node : fe_.nodes)
      if (node.norm() > far.norm()) far = node;
    return far;
  }
  return Eigen::Vector3d(central_ ? 0.5 * length_ : length_, 0, 0);
}

}  // namespace orbiflex
