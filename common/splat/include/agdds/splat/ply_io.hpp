#pragma once
// The map as a 3D Gaussian splatting .ply, the format of the original 3DGS code that common splat
// viewers open: binary little endian, one vertex per Gaussian with float properties
//   x y z nx ny nz f_dc_0 f_dc_1 f_dc_2 opacity scale_0 scale_1 scale_2 rot_0 rot_1 rot_2 rot_3
// where f_dc is our SH DC colour, opacity our logit, scale_k our log scale (all three equal: the
// Gaussians are isotropic), normals 0 and rot the identity quaternion (w, x, y, z) = (1, 0, 0, 0).
// Optionally followed by our `target_logit` (viewers ignore properties they do not know).

#include <string>

#include "agdds/splat/gaussian_map.hpp"

namespace agdds::splat {

struct PlyWriteOptions {
  bool target_logit = true;  ///< append the extra property `target_logit`
};

/// Writes `map` to `path`. Throws std::invalid_argument when map.validate() is not empty, and
/// std::runtime_error when the file cannot be written.
void write_3dgs_ply(const std::string& path, const GaussianMap& map, const PlyWriteOptions& options = {});

/// Reads a binary little endian 3DGS .ply (ours or another tool's): x y z, f_dc_0..2, opacity and
/// scale_0..2 are required, properties may come in any order, unknown ones (f_rest_*, normals) are
/// skipped. Anisotropic files get the mean of their three log scales; a missing target_logit
/// reads as 0. Throws std::runtime_error with the reason for anything else (ASCII or big endian
/// format, non-float properties, a truncated body, non-finite values).
GaussianMap read_3dgs_ply(const std::string& path);

}  // namespace agdds::splat
