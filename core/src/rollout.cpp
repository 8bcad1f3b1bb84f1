#include "omnidwa/rollout.hpp"

namespace omnidwa {

void RolloutBatch::resize(std::size_t n, std::size_t k) {
  count = n;
  poses_per_rollout = k;
  for (auto* a : {&px, &py, &pz, &qw, &qx, &qy, &qz}) a->resize(n * k);
}

void RolloutBatch::set_pose(std::size_t i, std::size_t k, const Pose& T) {
  const std::size_t j = index(i, k);
  px[j] = T.p_W.x();
  py[j] = T.p_W.y();
  pz[j] = T.p_W.z();
  qw[j] = T.q_W_B.w();
  qx[j] = T.q_W_B.x();
  qy[j] = T.q_W_B.y();
  qz[j] = T.q_W_B.z();
}

void compute_rollout(const Pose& T_W_B0, const Twist& xi, const Pose& end_W, double horizon_s,
                     RolloutBatch& rollouts, std::size_t i) {
  const std::size_t K = rollouts.poses_per_rollout;
  const Pose inc = twist_increment(xi, horizon_s / static_cast<double>(K));
  Vec3 p = T_W_B0.p_W;
  Quat q = T_W_B0.q_W_B;
  for (std::size_t k = 0; k + 1 < K; ++k) {
    // T_{k+1} = T_k * inc
    p = p + q * inc.p_W;
    q = q * inc.q_W_B;
    rollouts.set_pose(i, k, {p, q});
  }
  rollouts.set_pose(i, K - 1, end_W);
}

void compute_rollouts(const Pose& T_W_B0, const TwistBatch& twists, double horizon_s,
                      RolloutBatch& rollouts, std::size_t first, std::size_t last) {
  rollouts.horizon_s = horizon_s;
  for (std::size_t i = first; i < last; ++i) {
    const Twist xi = twists.get(i);
    compute_rollout(T_W_B0, xi, integrate_twist(T_W_B0, xi, horizon_s), horizon_s, rollouts, i);
  }
}

}  // namespace omnidwa
