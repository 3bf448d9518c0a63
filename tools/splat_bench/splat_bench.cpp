// splat_bench: steps/s and pixel-Gaussian blends/s of one training step (forward + backward) of
// the CPU splatting renderer on a synthetic table-top scene, the whole mapping training step
// (render, reference loss with SSIM, backward, Adam: MapTrainer::train), and the time of one
// candidate-view Fisher diagonal. Configurations run interleaved (round-robin) and the table reports medians,
// because the benchmark machines throttle by ~1.4x at times.

#include "agdds/cli/cli.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "agdds/mapping/map_trainer.hpp"
#include "agdds/mapping/training_loss.hpp"
#include "agdds/splat/splat_renderer.hpp"

namespace {

using agdds::splat::FisherDiagonal;
using agdds::splat::FisherSettings;
using agdds::splat::GaussianGradient;
using agdds::splat::GaussianMap;
using agdds::splat::RenderImages;
using agdds::splat::RenderSettings;
using agdds::splat::SplatRenderer;
using Clock = std::chrono::steady_clock;

/// A table top (0.5 m x 0.5 m plane at z = 0) with eight ball-shaped objects on it, covered by
/// n Gaussians whose size follows the surface area per Gaussian, as after mapping.
GaussianMap table_top_scene(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  struct Ball {
    Eigen::Vector3d centre;
    double radius_m;
  };
  std::vector<Ball> balls;
  double area_m2 = 0.25;
  for (int b = 0; b < 8; ++b) {
    const double r = 0.03 + 0.03 * u(rng);
    balls.push_back({{-0.15 + 0.3 * u(rng), -0.15 + 0.3 * u(rng), r}, r});
    area_m2 += 4 * M_PI * r * r;
  }
  const double spacing_m = std::sqrt(area_m2 / n);
  GaussianMap m;
  m.resize(n);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d p;
    if (u(rng) < 0.25 / area_m2) {
      p = {-0.25 + 0.5 * u(rng), -0.25 + 0.5 * u(rng), 0.002 * normal(rng)};
    } else {
      const Ball& b = balls[static_cast<size_t>(u(rng) * balls.size()) % balls.size()];
      p = b.centre + b.radius_m * Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    }
    m.means.row(i) = p.cast<float>().transpose();
    m.log_scales[i] = static_cast<float>(std::log(0.6 * spacing_m) + 0.3 * normal(rng));
    m.opacity_logits[i] = static_cast<float>(1.0 + 1.5 * normal(rng));
    for (int c = 0; c < 3; ++c) m.colors(i, c) = static_cast<float>(normal(rng));
    m.target_logits[i] = static_cast<float>(normal(rng));
  }
  return m;
}

RenderImages random_image_gradient(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  RenderImages g;
  g.resize_zero(w, h);
  for (auto* ch : {&g.rgb, &g.depth_m, &g.alpha, &g.target})
    for (float& x : *ch) x = u(rng) / static_cast<float>(w * h);
  return g;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// Speed-up of a pure compute loop on `threads` threads over one thread: shows how many cores the
/// machine really gave this run (other jobs share them), to read the multithreaded rows against.
double parallel_speedup_probe(int threads) {
  agdds::splat::ThreadPool pool(threads);
  std::vector<double> sink(threads);
  auto spin = [&](int task, int) {
    double s = 0;
    for (int i = 0; i < 20000000; ++i) s += std::sqrt(static_cast<double>(i));
    sink[task] = s;
  };
  const auto t0 = Clock::now();
  pool.parallel_for(1, spin);
  const double one_ms = ms_since(t0);
  const auto t1 = Clock::now();
  pool.parallel_for(threads, spin);
  const double many_ms = ms_since(t1);
  return threads * one_ms / many_ms;
}

struct Config {
  int width, height, gaussians, threads;
};

struct Samples {
  std::vector<double> forward_ms, step_ms, loss_ms, train_ms;
  long long blends = 0;
};

/// The map's own render from `camera` as an observed frame (rgb clamped, depth where opaque).
agdds::mapping::TrainingFrame observed_frame(SplatRenderer& renderer, const GaussianMap& map,
                                             const agdds::camera::PinholeCamera& camera,
                                             const agdds::geometry::Pose& world_T_camera) {
  RenderImages img;
  renderer.render(map, camera, world_T_camera, img);
  agdds::mapping::TrainingFrame f = agdds::mapping::TrainingFrame::blank(camera, world_T_camera);
  for (size_t i = 0; i < f.depth_m.size(); ++i) {
    for (size_t k = 0; k < 3; ++k) f.rgb[3 * i + k] = std::clamp(img.rgb[3 * i + k], 0.0f, 1.0f);
    f.depth_m[i] = img.alpha[i] > 0.5f ? img.depth_m[i] : 0.0f;
    f.target_mask[i] = img.target[i] > 0.5f ? 1.0f : 0.0f;
  }
  return f;
}

/// The map with every mean moved by about a Gaussian's size: something left to fit.
GaussianMap perturbed(const GaussianMap& map, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal(0.f, 1.f);
  GaussianMap m = map;
  for (int i = 0; i < m.size(); ++i)
    for (int k = 0; k < 3; ++k) m.means(i, k) += std::exp(m.log_scales[i]) * normal(rng);
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  agdds::cli::App app{"CPU Gaussian splatting speed benchmark (prints a markdown table)"};
  int rounds = 5;
  int steps = 10;
  int fisher_calls = 5;
  unsigned seed = 1;
  bool quick = false;
  bool train = true;
  app.add_option("--rounds", rounds, "interleaved rounds over all configurations (medians over rounds)")
      ->check(agdds::cli::PositiveNumber);
  app.add_option("--steps", steps, "forward+backward steps per configuration per round")->check(agdds::cli::PositiveNumber);
  app.add_option("--fisher-calls", fisher_calls, "Fisher calls per round")->check(agdds::cli::PositiveNumber);
  app.add_option("--seed", seed, "scene seed");
  app.add_flag("--quick", quick, "only 160x160 with 20000 Gaussians (the mapping goal)");
  app.add_flag("!--no-train", train, "skip the whole training step (loss, Adam) columns");
  AGDDS_CLI_PARSE(app, argc, argv);

  const std::vector<std::pair<int, int>> sizes =
      quick ? std::vector<std::pair<int, int>>{{160, 160}} : std::vector<std::pair<int, int>>{{160, 160}, {320, 240}};
  const std::vector<int> counts = quick ? std::vector<int>{20000} : std::vector<int>{5000, 20000, 50000};
  const std::vector<int> thread_counts = {1, 2};
  std::vector<Config> configs;
  for (auto [w, h] : sizes)
    for (int n : counts)
      for (int t : thread_counts) configs.push_back({w, h, n, t});

  std::map<int, GaussianMap> scenes;
  for (int n : counts) scenes[n] = table_top_scene(n, seed);
  std::map<int, std::unique_ptr<SplatRenderer>> renderers;
  for (int t : thread_counts) renderers[t] = std::make_unique<SplatRenderer>(RenderSettings{t});
  // 45 degrees down onto the table from 0.6 m, 60 degree horizontal field of view.
  const agdds::geometry::Pose world_T_camera =
      agdds::geometry::look_at({0.42, 0.0, 0.45}, {0.0, 0.0, 0.03}, Eigen::Vector3d::UnitZ());
  auto camera_for = [](int w, int h) {
    return agdds::camera::PinholeCamera::from_horizontal_fov(w, h, 60.0 * M_PI / 180.0);
  };

  std::vector<double> probe;
  std::vector<Samples> samples(configs.size());
  std::map<int, std::vector<double>> fisher_ms;
  RenderImages img;
  GaussianGradient grad;
  FisherDiagonal fisher;
  for (int r = 0; r < rounds; ++r) {
    probe.push_back(parallel_speedup_probe(2));
    for (size_t c = 0; c < configs.size(); ++c) {
      const Config& cfg = configs[c];
      const auto cam = camera_for(cfg.width, cfg.height);
      const GaussianMap& map = scenes[cfg.gaussians];
      SplatRenderer& renderer = *renderers[cfg.threads];
      const RenderImages dL = random_image_gradient(cfg.width, cfg.height, 7);
      renderer.render(map, cam, world_T_camera, img);  // warm-up: sizes the workspace
      renderer.backward(map, dL, grad);
      double forward_ms = 0, step_ms = 0;
      for (int s = 0; s < steps; ++s) {
        const auto t0 = Clock::now();
        renderer.render(map, cam, world_T_camera, img);
        forward_ms += ms_since(t0);
        renderer.backward(map, dL, grad);
        step_ms += ms_since(t0);
      }
      samples[c].forward_ms.push_back(forward_ms / steps);
      samples[c].step_ms.push_back(step_ms / steps);
      samples[c].blends = renderer.last_blend_count();
      if (train) {
        // The whole training step, and the loss (value + gradient) alone.
        const agdds::mapping::TrainingFrame frame = observed_frame(renderer, map, cam, world_T_camera);
        agdds::mapping::TrainingLoss loss({}, {}, cfg.threads);
        RenderImages dL_loss;
        renderer.render(map, cam, world_T_camera, img);
        loss.evaluate(img, frame, dL_loss);  // warm-up
        const auto t0 = Clock::now();
        for (int s = 0; s < steps; ++s) loss.evaluate(img, frame, dL_loss);
        samples[c].loss_ms.push_back(ms_since(t0) / steps);
        agdds::mapping::MapTrainerSettings ts;
        ts.thread_count = cfg.threads;
        ts.refine_every = 1000000;  // the step itself, without refinement
        ts.adam.scene_extent_m = 0.5;
        agdds::mapping::MapTrainer trainer(perturbed(map, 3), ts);
        trainer.add_frame(frame);
        trainer.train(2);  // warm-up
        const auto t1 = Clock::now();
        trainer.train(steps);
        samples[c].train_ms.push_back(ms_since(t1) / steps);
      }
    }
    for (int t : thread_counts) {
      const auto cam = camera_for(160, 160);
      SplatRenderer& renderer = *renderers[t];
      renderer.fisher_means(scenes[20000], cam, world_T_camera, FisherSettings{}, fisher);
      const auto t0 = Clock::now();
      for (int k = 0; k < fisher_calls; ++k)
        renderer.fisher_means(scenes[20000], cam, world_T_camera, FisherSettings{}, fisher);
      fisher_ms[t].push_back(ms_since(t0) / fisher_calls);
    }
  }

  std::printf("Forward + backward per training step (median of %d interleaved rounds of %d steps)\n\n", rounds,
              steps);
  std::printf("| image | Gaussians | threads | forward ms | fwd+bwd ms | steps/s | blends/step | Mblends/s |%s\n",
              train ? " loss ms | training step ms | 1000 steps s |" : "");
  std::printf("|---|---|---|---|---|---|---|---|%s\n", train ? "---|---|---|" : "");
  for (size_t c = 0; c < configs.size(); ++c) {
    const Config& cfg = configs[c];
    const double f = median(samples[c].forward_ms), s = median(samples[c].step_ms);
    std::printf("| %dx%d | %d | %d | %.2f | %.2f | %.0f | %lld | %.1f |", cfg.width, cfg.height, cfg.gaussians,
                cfg.threads, f, s, 1000.0 / s, samples[c].blends, samples[c].blends / (s * 1e3));
    if (train) {
      const double t = median(samples[c].train_ms);
      std::printf(" %.2f | %.2f | %.1f |", median(samples[c].loss_ms), t, t);
    }
    std::printf("\n");
  }
  std::printf("\nCores available: a pure compute loop ran %.2fx faster on 2 threads than on 1 (median; 2.00 = two free cores)\n",
              median(probe));
  std::printf("\nFisher diagonal over means, one candidate view, 160x160, 20000 Gaussians, depth term\n\n");
  std::printf("| threads | ms per view |\n|---|---|\n");
  for (int t : thread_counts) std::printf("| %d | %.2f |\n", t, median(fisher_ms[t]));
  return 0;
}
