// view_selection_bench: time of one view selection (192 candidates scored) on a synthetic
// table-top map, per method and thread count, at mapping's training resolution (160 x 120 of the
// 320 x 240, 90 degree camera). Configurations run interleaved (round-robin); the table reports
// medians. See docs/view_selection.md.

#include "agdds/cli/cli.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "agdds/splat/render_images.hpp"
#include "agdds/splat/splat_renderer.hpp"
#include "agdds/splat/thread_pool.hpp"
#include "agdds/view_selection/view_selector.hpp"
#include "agdds/views/candidate_views.hpp"

namespace {

using agdds::splat::GaussianMap;
using namespace agdds::view_selection;
using Clock = std::chrono::steady_clock;

struct Ball {
  Eigen::Vector3d centre;
  double radius_m;
};

/// A 0.5 m x 0.5 m table top at z = 0 centred on `centre_xy` with eight balls of radius 3-6 cm,
/// covered by n Gaussians sized from the surface area per Gaussian (as tools/splat_bench).
/// balls[0] sits at the centre: the target.
GaussianMap table_top_scene(int n, const Eigen::Vector3d& centre_xy, unsigned seed, std::vector<Ball>& balls) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  double area_m2 = 0.25;
  for (int b = 0; b < 8; ++b) {
    const double r = 0.03 + 0.03 * u(rng);
    const Eigen::Vector3d offset = b == 0 ? Eigen::Vector3d::Zero()
                                          : Eigen::Vector3d(-0.18 + 0.36 * u(rng), -0.18 + 0.36 * u(rng), 0.0);
    balls.push_back({centre_xy + offset + Eigen::Vector3d(0, 0, r), r});
    area_m2 += 4 * M_PI * r * r;
  }
  const double spacing_m = std::sqrt(area_m2 / n);
  GaussianMap m;
  m.resize(n);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d p;
    if (u(rng) < 0.25 / area_m2) {
      p = centre_xy + Eigen::Vector3d(-0.25 + 0.5 * u(rng), -0.25 + 0.5 * u(rng), 0.002 * normal(rng));
    } else {
      const Ball& b = balls[static_cast<size_t>(u(rng) * balls.size()) % balls.size()];
      p = b.centre + b.radius_m * Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    }
    m.means.row(i) = p.cast<float>().transpose();
    m.log_scales[i] = static_cast<float>(std::log(0.6 * spacing_m) + 0.3 * normal(rng));
    m.opacity_logits[i] = static_cast<float>(2.0 + 1.0 * normal(rng));
    for (int c = 0; c < 3; ++c) m.colors(i, c) = static_cast<float>(normal(rng));
    m.target_logits[i] = static_cast<float>(normal(rng));
  }
  return m;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Speed-up of a pure compute loop on 2 threads over 1: how many cores this run really had.
double parallel_speedup_probe() {
  agdds::splat::ThreadPool pool(2);
  std::vector<double> sink(2);
  auto spin = [&](int task, int) {
    double s = 0;
    for (int i = 0; i < 20000000; ++i) s += std::sqrt(static_cast<double>(i));
    sink[task] = s;
  };
  auto t0 = Clock::now();
  pool.parallel_for(1, spin);
  const double one = std::chrono::duration<double>(Clock::now() - t0).count();
  t0 = Clock::now();
  pool.parallel_for(2, spin);
  const double two = std::chrono::duration<double>(Clock::now() - t0).count();
  return 2.0 * one / two;
}

}  // namespace

int main(int argc, char** argv) {
  agdds::cli::App app{"View selection speed benchmark (prints a markdown table)"};
  int rounds = 5, gaussians = 25000, candidates = 192, width = 160, height = 120;
  std::vector<int> thread_counts = {1, 2};
  std::vector<std::string> method_names = {"activegrasp", "activegrasp_full", "fisherrf", "breyer", "random"};
  bool quick = false;
  app.add_option("--rounds", rounds, "interleaved rounds per configuration")->check(agdds::cli::PositiveNumber);
  app.add_option("--gaussians", gaussians, "Gaussians in the synthetic map")->check(agdds::cli::PositiveNumber);
  app.add_option("--candidates", candidates, "candidate views per selection")->check(agdds::cli::PositiveNumber);
  app.add_option("--width", width, "H_v image width (90 degree horizontal field of view)")->check(agdds::cli::PositiveNumber);
  app.add_option("--height", height, "H_v image height")->check(agdds::cli::PositiveNumber);
  app.add_option("--threads", thread_counts, "thread counts")->check(agdds::cli::PositiveNumber);
  app.add_option("--methods", method_names, "methods (activegrasp_full: activegrasp without the support crop)");
  app.add_flag("--quick", quick, "1 round, 5000 Gaussians, 48 candidates (smoke run)");
  AGDDS_CLI_PARSE(app, argc, argv);
  if (quick) {
    rounds = 1;
    gaussians = 5000;
    candidates = 48;
  }
  std::vector<Method> methods;
  std::vector<bool> full_image;
  for (const std::string& name : method_names) {
    full_image.push_back(name == "activegrasp_full");
    const std::optional<Method> m = parse_method(full_image.back() ? "activegrasp" : name);
    if (!m) {
      std::fprintf(stderr, "unknown method '%s'\n", name.c_str());
      return 2;
    }
    methods.push_back(*m);
  }

  const Eigen::Vector3d table_centre(0.5, 0.0, 0.0);
  std::vector<Ball> balls;
  const GaussianMap map = table_top_scene(gaussians, table_centre, 7, balls);
  const Eigen::Vector3d target = balls[0].centre;
  const agdds::camera::PinholeCamera camera = agdds::camera::PinholeCamera::from_horizontal_fov(width, height, M_PI / 2);

  // Two fixed views taken (the episode's), their H_D and depth images; a random J.
  agdds::splat::SplatRenderer renderer(agdds::splat::RenderSettings{2});
  agdds::splat::FisherAccumulator h_d(map.size());
  agdds::splat::FisherDiagonal h_v;
  std::vector<DepthView> taken;
  for (const agdds::geometry::Pose& pose : agdds::views::episode_fixed_views(target, 2, 0.4, M_PI / 4)) {
    renderer.fisher_means(map, camera, pose, {}, h_v);
    h_d.add_view(h_v);
    agdds::splat::RenderImages img;
    renderer.render(map, camera, pose, img);
    DepthView v;
    v.camera = camera;
    v.world_T_camera = pose;
    v.depth_m = img.depth_m;
    taken.push_back(std::move(v));
  }
  std::mt19937 rng(3);
  std::normal_distribution<double> n01;
  // J as the inference service gives it: non-zero only on the Gaussians behind the model's
  // points, here up to 1024 within 1.5 target radii of the target centre.
  MeanRows j = MeanRows::Zero(map.size(), 3);
  int support = 0;
  for (int i = 0; i < j.rows() && support < 1024; ++i) {
    if ((map.means.row(i).cast<double>().transpose() - target).norm() > 1.5 * balls[0].radius_m) continue;
    for (int k = 0; k < 3; ++k) j(i, k) = 1e-3 * n01(rng);
    ++support;
  }
  AxisBox box;
  box.min_m = target - Eigen::Vector3d::Constant(balls[0].radius_m);
  box.max_m = target + Eigen::Vector3d::Constant(balls[0].radius_m);

  std::vector<std::unique_ptr<ViewSelector>> selectors, full_selectors;
  for (int t : thread_counts) {
    SelectorSettings s;
    s.thread_count = t;
    selectors.push_back(std::make_unique<ViewSelector>(s));
    s.crop_to_gradient_support = false;
    full_selectors.push_back(std::make_unique<ViewSelector>(s));
  }
  struct Samples {
    std::vector<double> total_ms, scoring_ms;
    int chosen = -1;
    double chosen_score = 0;
  };
  std::vector<Samples> samples(methods.size() * thread_counts.size());
  std::vector<double> probe;
  // Reference: one candidate's H_v alone, by a renderer on 1 thread and by one on 2 threads (tile
  // parallel), and the blends of a forward render from that candidate.
  std::mt19937 candidate_rng(1);
  const agdds::geometry::Pose one_candidate = agdds::views::sample_candidate_views(target, 1, candidate_rng)[0];
  agdds::splat::SplatRenderer renderer_1(agdds::splat::RenderSettings{1});
  std::vector<double> single_1_ms, single_2_ms;
  agdds::splat::RenderImages scratch;
  renderer.render(map, camera, one_candidate, scratch);
  const long long blends = renderer.last_blend_count();
  for (int round = 0; round < rounds; ++round) {
    probe.push_back(parallel_speedup_probe());
    for (int rep = 0; rep < 3; ++rep) {
      auto t0 = Clock::now();
      renderer_1.fisher_means(map, camera, one_candidate, {}, h_v);
      single_1_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      t0 = Clock::now();
      renderer.fisher_means(map, camera, one_candidate, {}, h_v);
      single_2_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
    for (std::size_t m = 0; m < methods.size(); ++m) {
      for (std::size_t t = 0; t < thread_counts.size(); ++t) {
        SelectionInput in;
        in.method = methods[m];
        in.target_centre = target;
        in.candidate_count = candidates;
        in.seed = 100 + round;
        in.camera = camera;
        in.map = &map;
        in.h_d = &h_d.total();
        in.entropy_gradient = &j;
        in.views_taken = &taken;
        in.target_box = box;
        const SelectionResult r = (full_image[m] ? full_selectors : selectors)[t]->select(in);
        if (!r.ok()) {
          std::fprintf(stderr, "%s failed: %s\n", method_name(methods[m]), r.failure.c_str());
          return 1;
        }
        Samples& s = samples[m * thread_counts.size() + t];
        s.total_ms.push_back(1e3 * r.total_seconds);
        s.scoring_ms.push_back(1e3 * r.scoring_seconds);
        s.chosen = r.chosen_index;
        s.chosen_score = r.chosen_score;
      }
    }
  }

  std::printf("view selection: %d candidates, %d Gaussians (J non-zero on %d), H_v at %dx%d (90 degree hfov), %d rounds\n\n",
              candidates, map.size(), support, width, height, rounds);
  std::printf("| method | threads | select ms (median) | min ms | max ms | scoring ms (median) | ms per candidate | chosen (last round): index, score |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (std::size_t m = 0; m < methods.size(); ++m)
    for (std::size_t t = 0; t < thread_counts.size(); ++t) {
      const Samples& s = samples[m * thread_counts.size() + t];
      std::printf("| %s | %d | %.1f | %.1f | %.1f | %.1f | %.3f | %d, %.6g |\n", method_names[m].c_str(), thread_counts[t],
                  median(s.total_ms), *std::min_element(s.total_ms.begin(), s.total_ms.end()),
                  *std::max_element(s.total_ms.begin(), s.total_ms.end()), median(s.scoring_ms),
                  median(s.scoring_ms) / candidates, s.chosen, s.chosen_score);
    }
  std::printf("\nOne candidate's H_v alone (median of %zu): %.1f ms on a 1-thread renderer, %.1f ms on a 2-thread "
              "renderer; a forward render from it composites %lld blends\n",
              single_1_ms.size(), median(single_1_ms), median(single_2_ms), blends);
  std::printf("\nCores available: a pure compute loop ran %.2fx faster on 2 threads than on 1 (median; 2.00 = two free cores)\n",
              median(probe));
  return 0;
}
