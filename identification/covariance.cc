#include "identification/covariance.h"

#include <cmath>
#include <utility>

#include <ceres/ceres.h>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

namespace nanoteleop::identification {

Eigen::MatrixXd EvaluateDenseJacobian(ceres::Problem* problem, const std::vector<double*>& blocks, bool apply_loss) {
  const auto p = static_cast<Eigen::Index>(blocks.size());
  // Residual block by residual block straight into the dense columns (every block here has size 1, so a block's
  // row-major m × 1 Jacobian is a contiguous column segment), in the order Problem::Evaluate uses. Going through
  // Problem::Evaluate's CRSMatrix instead costs a sparse copy of J as large as the solve's own evaluations.
  std::vector<ceres::ResidualBlockId> residual_blocks;
  problem->GetResidualBlocks(&residual_blocks);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(problem->NumResiduals(), p);
  std::vector<double*> parameter_blocks;
  std::vector<double*> jacobians;
  std::vector<double> residuals;
  Eigen::Index row = 0;
  for (const ceres::ResidualBlockId id : residual_blocks) {
    problem->GetParameterBlocksForResidualBlock(id, &parameter_blocks);
    const int rows = problem->GetCostFunctionForResidualBlock(id)->num_residuals();
    jacobians.assign(parameter_blocks.size(), nullptr);
    for (size_t k = 0; k < parameter_blocks.size(); ++k) {
      for (Eigen::Index column = 0; column < p; ++column) {
        if (blocks[static_cast<size_t>(column)] == parameter_blocks[k]) jacobians[k] = dense.col(column).data() + row;
      }
    }
    residuals.resize(static_cast<size_t>(rows));
    double cost = 0.0;
    // A failed evaluation (a cost function returning false at these values) leaves no Jacobian: return 0 × p.
    if (!problem->EvaluateResidualBlock(id, apply_loss, &cost, residuals.data(), jacobians.data())) {
      return Eigen::MatrixXd(0, p);
    }
    row += rows;
  }
  return dense;
}

Eigen::MatrixXd CorrelationFromCovariance(const Eigen::MatrixXd& covariance) {
  const Eigen::Index n = covariance.rows();
  Eigen::MatrixXd correlation = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      if (i == j) continue;
      const double d = covariance(i, i) * covariance(j, j);
      correlation(i, j) = d > 0.0 ? covariance(i, j) / std::sqrt(d) : 0.0;
    }
  }
  return correlation;
}

std::vector<bool> FindIdentifiableColumns(const Eigen::MatrixXd& jacobian) {
  const Eigen::Index p = jacobian.cols();
  std::vector<bool> identifiable(static_cast<size_t>(p), true);
  if (p == 0 || jacobian.rows() == 0) return identifiable;
  Eigen::MatrixXd scaled = jacobian;
  for (Eigen::Index j = 0; j < p; ++j) {
    const double norm = scaled.col(j).stableNorm();
    if (norm > 0.0) {
      scaled.col(j) /= norm;
    } else {
      identifiable[static_cast<size_t>(j)] = false;  // the residuals do not depend on it at all
    }
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(scaled, Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  const double s_max = s.size() > 0 ? s(0) : 0.0;
  for (Eigen::Index k = 0; k < s.size(); ++k) {
    if (s(k) <= 1e-7 * s_max) {
      for (Eigen::Index j = 0; j < p; ++j) {
        if (std::abs(svd.matrixV()(j, k)) > 0.1) identifiable[static_cast<size_t>(j)] = false;
      }
    }
  }
  // A thin SVD of a matrix with fewer rows than columns misses the null directions beyond the row count.
  if (jacobian.rows() < p) {
    for (Eigen::Index j = 0; j < p; ++j) identifiable[static_cast<size_t>(j)] = false;
  }
  return identifiable;
}

namespace {

constexpr double kMinReciprocalConditionNumber = 1e-14;

// (JᵀJ)⁻¹ = V·S⁻²·Vᵀ from the singular values S and right singular vectors V of J, obtained as the eigen-
// decomposition of the column-normalised Gram matrix Ĵ ᵀĴ (Ĵ = J·D⁻¹, D the column norms; λ_i = s_i²): one pass
// over the N × p Jacobian instead of an SVD of it (p <= 32, N up to 10⁵). Eigenvalues with λ/λ_max < 1e-14
// (s/s_max < 1e-7) make J rank-deficient: refused (false) unless `pseudo_inverse`, which drops them
// (Moore–Penrose) — the rule of ceres::Covariance's DENSE_SVD with min_reciprocal_condition_number = 1e-14 and
// null_space_rank 0 / −1. Forming the Gram matrix squares the condition number, so a direction with
// λ/λ_max near 1e-14 is decided to round-off; the normalisation keeps everything else accurate (relative error
// ~1e-16·cond(Ĵ)²). Scaling by the column norms also avoids overflow for a finite but huge column.
bool DenseSvdCovariance(const Eigen::MatrixXd& jacobian, bool pseudo_inverse, Eigen::MatrixXd* out) {
  const Eigen::Index p = jacobian.cols();
  Eigen::VectorXd norm(p);
  for (Eigen::Index j = 0; j < p; ++j) {
    norm(j) = jacobian.col(j).stableNorm();
    if (!std::isfinite(norm(j))) return false;
    if (!(norm(j) > 0.0)) {
      if (!pseudo_inverse) return false;  // the residuals do not depend on this parameter at all
      norm(j) = 1.0;
    }
  }
  Eigen::MatrixXd gram(p, p);
  for (Eigen::Index i = 0; i < p; ++i) {
    for (Eigen::Index j = i; j < p; ++j) {
      gram(i, j) = gram(j, i) = (jacobian.col(i) / norm(i)).dot(jacobian.col(j) / norm(j));
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(gram);
  if (eigen.info() != Eigen::Success) return false;
  const Eigen::VectorXd& lambda = eigen.eigenvalues();  // ascending
  const double lambda_max = lambda(p - 1);
  if (!(lambda_max > 0.0)) return false;
  Eigen::VectorXd inverse = Eigen::VectorXd::Zero(p);
  for (Eigen::Index i = 0; i < p; ++i) {
    if (lambda(i) / lambda_max < kMinReciprocalConditionNumber) {
      if (!pseudo_inverse) return false;
      continue;
    }
    inverse(i) = 1.0 / lambda(i);
  }
  const Eigen::MatrixXd& v = eigen.eigenvectors();
  const Eigen::VectorXd inverse_norm = norm.cwiseInverse();
  *out = inverse_norm.asDiagonal() * (v * inverse.asDiagonal() * v.transpose()) * inverse_norm.asDiagonal();
  return out->allFinite();
}

bool TryCovariance(ceres::Problem* problem, const std::vector<double*>& blocks, ceres::CovarianceAlgorithmType type,
                   bool pseudo_inverse, Eigen::MatrixXd* out) {
  ceres::Covariance::Options options;
  options.algorithm_type = type;
  options.apply_loss_function = true;
  options.num_threads = 1;
  options.min_reciprocal_condition_number = kMinReciprocalConditionNumber;
  if (type == ceres::DENSE_SVD) options.null_space_rank = pseudo_inverse ? -1 : 0;
  ceres::Covariance covariance(options);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (size_t i = 0; i < blocks.size(); ++i) {
    for (size_t j = i; j < blocks.size(); ++j) pairs.emplace_back(blocks[i], blocks[j]);
  }
  if (!covariance.Compute(pairs, problem)) return false;
  const auto n = static_cast<Eigen::Index>(blocks.size());
  out->resize(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i; j < n; ++j) {
      double value = 0.0;
      if (!covariance.GetCovarianceBlock(blocks[static_cast<size_t>(i)], blocks[static_cast<size_t>(j)], &value)) {
        return false;
      }
      (*out)(i, j) = value;
      (*out)(j, i) = value;
    }
  }
  return out->allFinite();
}
}  // namespace

CovarianceEstimate EstimateCovariance(ceres::Problem* problem, const std::vector<double*>& blocks) {
  CovarianceEstimate estimate;
  estimate.identifiable.assign(blocks.size(), true);
  if (blocks.empty()) {
    estimate.ok = true;
    estimate.method = "none (no free parameters)";
    return estimate;
  }
  // A non-finite Jacobian (a model evaluated outside its domain, e.g. Sneddon's sphere indented deeper than R)
  // makes Eigen's SVD crash: report the failure instead. The loss-corrected Jacobian is what the covariance
  // uses (as ceres::Covariance with apply_loss_function).
  const auto n = static_cast<Eigen::Index>(blocks.size());
  const bool small = blocks.size() <= kDenseCovarianceMaxParameters;
  const Eigen::MatrixXd jacobian = EvaluateDenseJacobian(problem, blocks, true);
  bool finite = jacobian.rows() > 0 && jacobian.allFinite();
  for (Eigen::Index j = 0; finite && j < jacobian.cols(); ++j) finite = std::isfinite(jacobian.col(j).stableNorm());
  if (!finite) {
    estimate.method = "failed (Jacobian at the solution not finite, overflowing or not evaluable)";
    estimate.covariance = Eigen::MatrixXd::Zero(n, n);
    return estimate;
  }
  // Few parameters (every fit here): the SVD of the dense J directly, cheaper than SuiteSparse's QR set-up.
  if (small ? DenseSvdCovariance(jacobian, false, &estimate.covariance)
            : TryCovariance(problem, blocks, ceres::SPARSE_QR, false, &estimate.covariance)) {
    estimate.ok = true;
    estimate.method = small ? "DENSE_SVD" : "SPARSE_QR";
    return estimate;
  }
  estimate.rank_deficient = true;
  estimate.identifiable = FindIdentifiableColumns(EvaluateDenseJacobian(problem, blocks));
  if (small ? DenseSvdCovariance(jacobian, true, &estimate.covariance)
            : TryCovariance(problem, blocks, ceres::DENSE_SVD, true, &estimate.covariance)) {
    estimate.ok = true;
    estimate.method = "DENSE_SVD (rank-deficient)";
  } else {
    estimate.method = "failed (SPARSE_QR and DENSE_SVD)";
    estimate.covariance = Eigen::MatrixXd::Zero(n, n);
  }
  return estimate;
}

}  // namespace nanoteleop::identification
