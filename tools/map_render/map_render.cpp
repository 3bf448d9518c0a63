// agdds_map_render: a Gaussian map (.ply) seen from any camera: rgb, expected depth (colour map)
// and the target probability, side by side in one PNG.
//   agdds_map_render map.ply --eye 0.5,-0.4,0.4 --look-at 0.5,0,0 -o view.png

#include "agdds/cli/cli.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "agdds/geometry/se3.hpp"
#include "agdds/image_io/image_io.hpp"
#include "agdds/splat/ply_io.hpp"
#include "agdds/splat/splat_renderer.hpp"

int main(int argc, char** argv) {
  using namespace agdds;
  agdds::cli::App app{"Render a 3DGS .ply from a camera pose to a PNG (rgb | depth | target probability)"};
  std::string ply, out = "map_render.png";
  std::vector<double> eye{0.5, -0.45, 0.45}, look{0.5, 0.0, 0.0};
  int width = 320, height = 240, threads = 2;
  double hfov_deg = 90.0;
  app.add_option("ply", ply, "map file (.ply)")->required()->check(agdds::cli::ExistingFile);
  app.add_option("--eye", eye, "camera position x,y,z (m, world)")->delimiter(',')->expected(3);
  app.add_option("--look-at", look, "point the optical axis passes through x,y,z (m)")->delimiter(',')->expected(3);
  app.add_option("--width", width)->check(agdds::cli::Range(8, 4096));
  app.add_option("--height", height)->check(agdds::cli::Range(8, 4096));
  app.add_option("--hfov-deg", hfov_deg, "horizontal field of view")->check(agdds::cli::Range(5.0, 170.0));
  app.add_option("--threads", threads)->check(agdds::cli::Range(1, 64));
  app.add_option("-o,--out", out, "PNG to write (its folder is created if missing)");
  AGDDS_CLI_PARSE(app, argc, argv);
  try {
    // The PNG's folder is made before the render, so a typo in -o costs nothing and writes where it says.
    if (const std::filesystem::path parent = std::filesystem::path(out).parent_path(); !parent.empty()) {
      std::error_code ec;
      std::filesystem::create_directories(parent, ec);
      if (ec) throw std::runtime_error("cannot create the folder " + parent.string() + " of -o " + out + ": " + ec.message());
    }
    const splat::GaussianMap map = splat::read_3dgs_ply(ply);
    const Eigen::Vector3d e(eye[0], eye[1], eye[2]), t(look[0], look[1], look[2]);
    if ((e - t).norm() < 1e-6) throw std::runtime_error("--eye and --look-at must differ");
    const camera::PinholeCamera cam = camera::PinholeCamera::from_horizontal_fov(width, height, hfov_deg * M_PI / 180);
    splat::SplatRenderer renderer(splat::RenderSettings{threads});
    splat::RenderImages img;
    renderer.render(map, cam, geometry::look_at(e, t), img);
    std::vector<float> depth = img.depth_m;
    for (std::size_t i = 0; i < depth.size(); ++i)
      if (img.alpha[i] < 0.5f) depth[i] = 0.0f;
    const auto [lo, hi] = image_io::depth_display_range(width, height, depth.data());
    const image_io::RgbImage panels = image_io::hstack({image_io::from_unit_floats(width, height, img.rgb.data(), 3),
                                                        image_io::colorize_depth(width, height, depth.data(), lo, hi),
                                                        image_io::from_unit_floats(width, height, img.target.data(), 1)},
                                                       {"map rgb", "map depth", "target probability"});
    image_io::write_png(out, image_io::with_depth_legend(panels, lo, hi));
    std::printf("%s: %d Gaussians rendered at %dx%d from (%.3f, %.3f, %.3f) -> %s\n", ply.c_str(), map.size(), width,
                height, e.x(), e.y(), e.z(), out.c_str());
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "agdds_map_render: %s\n", ex.what());
    return 1;
  }
  return 0;
}
