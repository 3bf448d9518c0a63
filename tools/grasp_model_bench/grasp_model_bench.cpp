// grasp_model_bench: how long the grasp model's numeric core takes on this machine (the model is
// untrained: timings only). Prints markdown tables.

#include <sys/resource.h>

#include "agdds/cli/cli.hpp"
#include <chrono>
#include <ctime>
#include <cstdio>
#include <random>

#include "agdds/grasp/gripper.hpp"
#include "agdds/grasp/se3_noise.hpp"
#include "agdds/inference/grasp_entropy.hpp"
#include "agdds/inference/grasp_model_file.hpp"
#include "agdds/inference/grasp_sampling.hpp"
#include "agdds/splat/thread_pool.hpp"

using namespace agdds;
using namespace agdds::inference;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}
double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

// A 6 x 4 x 10 cm box-shaped target on a table, with a neighbouring object 9 cm away: the target
// points on the box surface, the background on the table (within 12 cm) and the neighbour.
ScenePoints synthetic_scene(int target_count, int background_count, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ScenePoints s;
  s.centre_world = Eigen::Vector3d(0.5, 0.0, 0.05);
  const Eigen::Vector3d half(0.03, 0.02, 0.05);
  s.target.resize(3, target_count);
  for (int i = 0; i < target_count; ++i) {
    Eigen::Vector3d p(u(rng) * half.x(), u(rng) * half.y(), u(rng) * half.z());
    const int face = i % 3;
    p(face) = (u(rng) > 0 ? 1.0 : -1.0) * half(face);
    s.target.col(i) = p;
  }
  s.background.resize(3, background_count);
  for (int i = 0; i < background_count; ++i) {
    if (i % 3 == 2) {  // neighbour: a 4 cm cube surface centred 9 cm along +x
      Eigen::Vector3d p(u(rng), u(rng), u(rng));
      p(i % 2) = p(i % 2) > 0 ? 1.0 : -1.0;
      s.background.col(i) = Eigen::Vector3d(0.09, 0.0, -0.03) + 0.02 * p;
    } else {
      s.background.col(i) = Eigen::Vector3d(0.12 * u(rng), 0.12 * u(rng), -0.05);
    }
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  agdds::cli::App app("grasp_model_bench: timings of the grasp model (forward + gradient, Langevin, entropy gradient)");
  int threads = 2, samples = 512, steps = 100, fit_steps = 50, target_points = 512, background_points = 512;
  int hidden = 128;
  std::vector<int> scaling = {128, 256, 512, 1024};
  app.add_option("--threads", threads, "pool threads")->check(agdds::cli::PositiveNumber);
  app.add_option("--samples", samples, "Langevin samples N")->check(agdds::cli::PositiveNumber);
  app.add_option("--steps", steps, "annealed steps T")->check(agdds::cli::NonNegativeNumber);
  app.add_option("--fit-steps", fit_steps, "noise-free steps T_fit")->check(agdds::cli::NonNegativeNumber);
  app.add_option("--target-points", target_points)->check(agdds::cli::NonNegativeNumber);
  app.add_option("--background-points", background_points)->check(agdds::cli::NonNegativeNumber);
  app.add_option("--hidden-units", hidden)->check(agdds::cli::PositiveNumber);
  app.add_option("--scaling", scaling, "sample counts for the growth table");
  bool no_scaling = false;
  app.add_flag("--no-scaling", no_scaling, "skip the growth table");
  std::string model_path;
  app.add_option("--model", model_path,
                 "weights file (e.g. the shipped model): its samples stay on the target, unlike a random model's")
      ->check(agdds::cli::ExistingFile);
  AGDDS_CLI_PARSE(app, argc, argv);

  GraspEnergyArchitecture arch;
  arch.hidden_units = hidden;
  const GraspEnergyModel model = model_path.empty() ? GraspEnergyModel(arch, 1) : load_grasp_model(model_path).model;
  arch = model.architecture();
  const ScenePoints points = synthetic_scene(target_points, background_points, 7);
  auto t0 = std::chrono::steady_clock::now();
  const ScenePointIndex index = model.make_index(points);
  const double index_s = seconds_since(t0);

  std::printf("# grasp_model_bench\n\nmodel: %s, %d parameters (%d inputs, 2 x %d hidden, SiLU), head %s; points %d target + %d background; "
              "index built in %.1f us\n\n", model_path.empty() ? "randomly initialised" : model_path.c_str(), model.parameter_count(), arch.input_size(), arch.hidden_units,
              to_string(arch.head), target_points, background_points, 1e6 * index_s);

  // 1. One grasp on one core: grasps at the target (every kernel busy) and at the sampler's start.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Pose> near, start;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d approach = Eigen::Vector3d(0.5 * n(rng), 0.5 * n(rng), -1.0).normalized();
    near.push_back(grasp::make_tcp_frame(0.02 * Eigen::Vector3d(n(rng), n(rng), n(rng)), approach,
                                         Eigen::Vector3d(n(rng), n(rng), n(rng))));
    Pose g = Pose::Identity();
    g.linear() = grasp::uniform_rotation(rng);
    g.translation() = 0.125 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    start.push_back(g);
  }
  GraspEnergyWorkspace ws(arch);
  std::printf("## One grasp, one core\n\nwall clock, and this thread's CPU time in brackets (the machine is shared).\n\n"
              "| grasps | pairs within the cutoff | forward (us) | forward + dE_S/dpose (us) |\n|---|---|---|---|\n");
  for (const auto& [name, set] : {std::pair<const char*, const std::vector<Pose>*>{"at the target (2 cm)", &near},
                                  {"sampler start (12.5 cm spread)", &start}}) {
    double sink = 0.0, pairs = 0.0;
    for (int rep = 0; rep < 2; ++rep) {  // second round timed (warm caches)
      t0 = std::chrono::steady_clock::now();
      double c0 = thread_cpu_seconds();
      for (const Pose& g : *set) {
        sink += evaluate_grasp(model, index, g, 0.05, false, ws).head.energy_success;
        pairs += ws.pair_count();
      }
      const double fwd = seconds_since(t0) / set->size(), fwd_cpu = (thread_cpu_seconds() - c0) / set->size();
      t0 = std::chrono::steady_clock::now();
      c0 = thread_cpu_seconds();
      for (const Pose& g : *set) sink += evaluate_grasp(model, index, g, 0.05, true, ws).d_energy_success_d_pose(0);
      const double both = seconds_since(t0) / set->size(), both_cpu = (thread_cpu_seconds() - c0) / set->size();
      if (rep == 1)
        std::printf("| %s | %.0f | %.1f (%.1f) | %.1f (%.1f) |\n", name, pairs / (2.0 * set->size()), 1e6 * fwd, 1e6 * fwd_cpu,
                    1e6 * both, 1e6 * both_cpu);
    }
    if (sink == 12345.678) std::printf(" ");
  }

  // 2. Langevin and 3. the entropy gradient, on `threads` threads.
  splat::ThreadPool pool(threads);
  LangevinSettings settings;
  settings.annealed_steps = steps;
  settings.fit_steps = fit_steps;
  double sample_cpu_s = 0, entropy_cpu_s = 0;
  auto run = [&](int count, double& sample_s, double& entropy_s, double& eta) {
    settings.sample_count = count;
    auto t = std::chrono::steady_clock::now();
    double c = process_cpu_seconds();
    const LangevinResult r = sample_grasps(model, index, settings, pool);
    sample_s = seconds_since(t);
    sample_cpu_s = process_cpu_seconds() - c;
    t = std::chrono::steady_clock::now();
    c = process_cpu_seconds();
    const GraspEntropyGradient e = grasp_entropy_gradient(model, points, index, r.grasps, r.final_sigma, pool);
    entropy_s = seconds_since(t);
    entropy_cpu_s = process_cpu_seconds() - c;
    eta = e.eta;
  };
  double sample_s = 0, entropy_s = 0, eta = 0;
  run(samples, sample_s, entropy_s, eta);
  const double evaluations = double(samples) * (steps + fit_steps + 1);
  std::printf("\n## Sampling and entropy gradient, %d threads\n\nwall clock; process CPU time (all threads) in brackets.\n\n", threads);
  std::printf("| N | T + T_fit | Langevin (s) | wall per grasp step (us) | entropy gradient over %d points (s) | eta |\n|---|---|---|---|---|---|\n",
              target_points + background_points);
  std::printf("| %d | %d + %d | %.3f (%.3f) | %.2f | %.4f (%.4f) | %.4f |\n", samples, steps, fit_steps, sample_s, sample_cpu_s,
              1e6 * sample_s / evaluations, entropy_s, entropy_cpu_s, eta);
  {
    // A trained model pulls the samples onto the target, where each step sees ~10x the pairs:
    // the same run started within 2 cm of the centre approximates that regime.
    const double keep = settings.initial_translation_sigma_m;
    settings.initial_translation_sigma_m = 0.02;
    double s2 = 0, e2 = 0, eta2 = 0;
    run(samples, s2, e2, eta2);
    std::printf("| %d, started at the target (2 cm) | %d + %d | %.3f (%.3f) | %.2f | %.4f (%.4f) | %.4f |\n", samples, steps,
                fit_steps, s2, sample_cpu_s, 1e6 * s2 / evaluations, e2, entropy_cpu_s, eta2);
    settings.initial_translation_sigma_m = keep;
  }
  if (!no_scaling && !scaling.empty()) {
    std::printf("\n## Growth with N (%d threads, T + T_fit = %d + %d)\n\n| N | Langevin (s) | entropy gradient (s) |\n|---|---|---|\n",
                threads, steps, fit_steps);
    for (int count : scaling) {
      run(count, sample_s, entropy_s, eta);
      std::printf("| %d | %.3f (%.3f) | %.4f (%.4f) |\n", count, sample_s, sample_cpu_s, entropy_s, entropy_cpu_s);
    }
  }
  std::printf("\npeak resident memory: %.1f MB\n", peak_rss_mb());
  return 0;
}
