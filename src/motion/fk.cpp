// The field's forward kinematics (docs/protocols.md §3b, row vectors): one loop over joints in order,
// p_j = o_j * G_par + p_par, G_j = R_j * G_par, R_j = expmap_to_rotmat_martinez(triplet j).
// The root gets p_0 = o_0 + root_scale * root position, G_0 = R_0 (Martinez fkl / LearnTrajDep fkl_torch).
#include "motion/fk.hpp"

#include "core/error.hpp"

namespace rc::motion {

std::vector<Vec3> fk_expmap(const Skeleton& s, const double* rotations, const Vec3& root_position) {
  RC_ASSERT(rotations != nullptr, "fk_expmap: null rotations");
  const size_t n = s.parents.size();
  RC_ASSERT(s.offsets.size() == n, "fk_expmap: skeleton offsets/parents size mismatch");
  std::vector<Vec3> p(n);
  std::vector<Mat3> g(n);
  for (size_t j = 0; j < n; ++j) {
    const Vec3 r{rotations[3 * j], rotations[3 * j + 1], rotations[3 * j + 2]};
    const Mat3 rj = expmap_to_rotmat_martinez(r);
    const int par = s.parents[j];
    if (par < 0) {
      const double k = s.root_scale;  // root_position in the data's units, offsets in k times them
      p[j] = {s.offsets[j][0] + k * root_position[0], s.offsets[j][1] + k * root_position[1], s.offsets[j][2] + k * root_position[2]};
      g[j] = rj;
    } else {
      RC_ASSERT(static_cast<size_t>(par) < j, "fk_expmap: parent after child");
      const Vec3 o = vec_mat(s.offsets[j], g[static_cast<size_t>(par)]);  // o_j * G_par
      const Vec3& pp = p[static_cast<size_t>(par)];
      p[j] = {o[0] + pp[0], o[1] + pp[1], o[2] + pp[2]};
      g[j] = mat_mul(rj, g[static_cast<size_t>(par)]);                  // G_j = R_j * G_par
    }
  }
  return p;
}

std::vector<Vec3> fk_expmap(const Skeleton& s, const double* rotations) {
  return fk_expmap(s, rotations, Vec3{0.0, 0.0, 0.0});
}

}  // namespace rc::motion
