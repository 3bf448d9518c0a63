#include "episode_report.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace agdds::orchestrator {
namespace {

using json = nlohmann::json;

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof(b), f, v);
  return b;
}

bool exists(const EpisodeRecord& r, const std::string& name) {
  return std::filesystem::exists(std::filesystem::path(r.options.out_dir) / name);
}

}  // namespace

json summary_line(const EpisodeRecord& r) {
  json j{{"episode_id", r.options.episode_id},
         {"method", r.options.method},
         {"scene", r.options.scene_kind},
         {"seed", r.options.seed},
         {"num_objects", r.options.num_objects},
         {"completed", r.completed},
         {"views", r.view_ids.size()},
         {"lambda", r.options.lambda},
         {"ig_grasps", r.options.ig_grasps},
         {"active_views", r.options.method == "fixed" ? 0 : r.options.active_views},
         {"grasp_model", r.grasp_model},
         {"times", r.times.to_json()}};
  if (r.options.min_grasp_width_m > 0) j["min_grasp_width_m"] = r.options.min_grasp_width_m;
  if (r.completed) {
    j["outcome"] = outcome_name(r.outcome->outcome());
    j["p_success"] = r.outcome->executed().p_success();
    j["executed_index"] = r.outcome->executed_index();
    j["executed_width_m"] = r.outcome->executed().width_m();
    j["execution_details"] = r.outcome->details().to_string();  // arm_sim's why (pushed, lost in the lift, ...)
    j["mean_entropy_final"] = r.mean_entropy_final;
  } else {
    j["failure"] = {{"phase", r.failed_phase}, {"reason", r.failure}};
    if (r.interrupted) j["interrupted"] = true;
  }
  return j;
}

void write_report(const EpisodeRecord& r) {
  namespace fs = std::filesystem;
  if (r.options.out_dir.empty()) return;
  const json& rep = r.report;
  std::ofstream(fs::path(r.options.out_dir) / "report.json") << rep.dump(2) << "\n";

  std::ofstream md(fs::path(r.options.out_dir) / "report.md");
  const json& scene = rep.at("scene");
  md << "# Episode " << r.options.episode_id << "\n\n"
     << "Method **" << r.options.method << "**; scene " << r.options.scene_kind << ", seed " << r.options.seed << ", "
     << scene.value("objects", json::array()).size() << " objects, target " << scene.value("target_object_id", -1) << " ("
     << scene.value("target_family", std::string("-")) << "), hash " << scene.value("hash", std::string("-")) << ".\n\n";
  if (!r.grasp_model.empty()) md << "Grasp model: trained on " << r.grasp_model << ".\n\n";
  if (r.completed)
    md << "**Outcome: " << outcome_name(r.outcome->outcome()) << "** (executed candidate " << r.outcome->executed_index()
       << ", p_S " << fmt("%.3f", r.outcome->executed().p_success()) << ", target lifted "
       << fmt("%.1f", 100 * r.outcome->target_lift_m()) << " cm): " << r.outcome->details().to_string() << "\n\n";
  else
    md << (r.interrupted ? "**Interrupted** in the " : "**Not completed**: the ") << r.failed_phase
       << (r.interrupted ? " phase: " : " phase failed: ") << r.failure << "\n\n";

  md << "## Views\n\n| view | how | score | valid depth | target px | camera error (mm) | arm move (s, simulated) |\n"
     << "|---:|---|---:|---:|---:|---:|---:|\n";
  for (const auto& v : rep.at("views")) {
    const std::string how = v.value("kind", std::string("")) == "active"
                                ? v.value("method", std::string("")) + " step " + std::to_string(v.value("step", 0)) +
                                      ", candidate " + std::to_string(v.value("candidate_index", 0))
                                : "fixed";
    md << "| " << v.at("view_id") << " | " << how << " | "
       << (v.contains("score") ? fmt("%.4g", v.at("score").get<double>()) : "-") << " | "
       << fmt("%.0f %%", 100 * v.value("valid_depth_ratio", 0.0)) << " | " << v.value("target_pixels", 0) << " | "
       << fmt("%.2f", 1000 * v.value("position_error_m", 0.0)) << " | " << fmt("%.2f", v.value("arm_motion_s", 0.0))
       << " |\n";
  }
  if (exists(r, "views.png")) md << "\n![views](views.png)\n";

  for (const auto& s : rep.at("active_steps")) {
    md << "\n### Active step " << s.at("step") << "\n\n"
       << s.value("reachable", 0) << " of " << s.value("candidates", 0) << " candidates reachable; chose candidate "
       << s.value("chosen_index", 0) << " (score " << fmt("%.4g", s.value("chosen_score", 0.0)) << ", rank "
       << s.value("captured_rank", 0) << " reached) in " << fmt("%.2f", s.value("view_selection_compute_s", 0.0))
       << " s of view selection";
    if (s.contains("mean_entropy")) md << "; mean grasp entropy before it " << fmt("%.4f", s.at("mean_entropy").get<double>());
    md << ".\n";
    const std::string pic = s.value("picture", std::string(""));
    if (!pic.empty() && exists(r, pic)) md << "\n![candidates](" << pic << ")\n";
  }

  md << "\n## Maps\n\n| version | views | Gaussians | steps | final loss | H_D sum | PSNR at the views (dB) | time (s) |\n"
     << "|---:|---|---:|---:|---:|---:|---|---:|\n";
  for (const auto& m : rep.at("maps"))
    md << "| " << m.at("version") << " | " << m.at("view_ids").dump() << " | " << m.at("num_gaussians") << " | "
       << m.at("training_steps") << " | " << fmt("%.4f", m.at("final_loss").get<double>()) << " | "
       << fmt("%.4g", m.at("h_d_sum").get<double>()) << " | " << m.at("psnr_at_views_db").dump() << " | "
       << fmt("%.1f", m.at("time_s").get<double>()) << " |\n";
  for (const auto& m : rep.at("maps")) {
    const std::string pic = m.value("picture", std::string(""));
    if (exists(r, pic)) md << "\n![" << pic << "](" << pic << ")\n";
  }

  if (rep.contains("grasps")) {
    const json& g = rep.at("grasps");
    md << "\n## Grasps\n\n" << g.at("sampled") << " grasps sampled on the final map (mean entropy "
       << fmt("%.4f", g.at("mean_entropy").get<double>()) << ", best p_S " << fmt("%.3f", g.at("best_p_success").get<double>())
       << "); the best " << g.at("sent_to_arm") << " went to arm_sim, which executed the first it could reach.\n";
    if (exists(r, "grasps.png")) md << "\n![grasps](grasps.png)\n";
    if (exists(r, "executed.png")) md << "\n![executed](executed.png)\n";
  }

  const json& t = rep.at("times");
  md << "\n## Time per module\n\n| module | seconds |\n|---|---:|\n";
  for (const char* k : {"scene_reset_s", "camera_moves_s", "mapping_s", "inference_s", "view_selection_s", "execution_s", "total_s"})
    md << "| " << std::string(k).substr(0, std::string(k).size() - 2) << " | " << fmt("%.2f", t.value(k, 0.0)) << " |\n";
  md << "| arm motion (simulated) | " << fmt("%.2f", t.value("arm_motion_sim_s", 0.0)) << " |\n";
}

}  // namespace agdds::orchestrator
