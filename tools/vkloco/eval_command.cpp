// `vkloco eval ate|rpe REF EST`: the TUM RGB-D benchmark's trajectory metrics of an
// estimated trajectory against a reference, both TUM files (engine/eval).
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "vkloco/error.hpp"
#include "vkloco/eval/trajectory_metrics.hpp"
#include "vkloco/io/trajectory.hpp"

namespace vkloco::cli {
namespace {

struct EvalOptions {
  std::string ref;
  std::string est;
  double max_difference_s = 0.02;
  double delta_s = 1.0;
  bool no_align = false;
};

void require_positive(const char* flag, double value) {
  if (!(std::isfinite(value) && value > 0.0)) {
    char got[32];
    std::snprintf(got, sizeof got, "%g", value);
    throw Error(std::string(flag) + " must be > 0 seconds, got " + got);
  }
}

struct Trajectories {
  std::vector<io::StampedPose> ref;
  std::vector<io::StampedPose> est;
};

Trajectories read_trajectories(const EvalOptions& o) {
  require_positive("--max-difference", o.max_difference_s);
  return {io::read_tum_trajectory(o.ref), io::read_tum_trajectory(o.est)};
}

// The metric's own errors (too few associated poses) name both files.
template <class Metric>
auto evaluate(const EvalOptions& o, const Metric& metric) {
  try {
    return metric();
  } catch (const Error& e) {
    throw Error("EST " + o.est + " against REF " + o.ref + ": " + e.what());
  }
}

// <prefix>_{rmse,mean,median,std,min,max}_<unit>
void add_statistics(nlohmann::json& out, const std::string& prefix, const std::string& unit,
                    const eval::ErrorStatistics& s) {
  out[prefix + "_rmse_" + unit] = s.rmse;
  out[prefix + "_mean_" + unit] = s.mean;
  out[prefix + "_median_" + unit] = s.median;
  out[prefix + "_std_" + unit] = s.std;
  out[prefix + "_min_" + unit] = s.min;
  out[prefix + "_max_" + unit] = s.max;
}

void print_statistics(const char* label, const char* unit, const eval::ErrorStatistics& s) {
  std::printf("  %-22s rmse %.6f  mean %.6f  median %.6f  std %.6f  min %.6f  max %.6f %s\n", label, s.rmse, s.mean,
              s.median, s.std, s.min, s.max, unit);
}

int run_ate(const EvalOptions& o, const GlobalOptions& global) {
  const Trajectories t = read_trajectories(o);
  const eval::AteResult ate = evaluate(o, [&] {
    return eval::absolute_trajectory_error(t.ref, t.est, {.max_difference_s = o.max_difference_s, .align = !o.no_align});
  });
  const Eigen::Vector3d translation = ate.ref_T_est.translation();
  const Eigen::Quaterniond rotation(ate.ref_T_est.rotation());
  if (global.json) {
    nlohmann::json out{{"metric", "ate"},
                       {"ref", o.ref},
                       {"est", o.est},
                       {"pairs", ate.pairs},
                       {"max_difference_s", o.max_difference_s},
                       {"aligned", !o.no_align},
                       {"ref_T_est", {translation.x(), translation.y(), translation.z(), rotation.x(), rotation.y(),
                                      rotation.z(), rotation.w()}}};
    add_statistics(out, "ate", "m", ate.translation_m);
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  std::printf("ATE of %s against %s: %zu associated poses (within %g s), %s\n", o.est.c_str(), o.ref.c_str(),
              ate.pairs, o.max_difference_s, o.no_align ? "not aligned" : "rigidly aligned (no scale)");
  print_statistics("translation", "m", ate.translation_m);
  if (!o.no_align) {
    std::printf("  alignment ref_T_est    t %.6f %.6f %.6f m, rotation %.4f deg\n", translation.x(), translation.y(),
                translation.z(), Eigen::AngleAxisd(ate.ref_T_est.rotation()).angle() * 180.0 / M_PI);
  }
  return 0;
}

int run_rpe(const EvalOptions& o, const GlobalOptions& global) {
  require_positive("--delta", o.delta_s);
  const Trajectories t = read_trajectories(o);
  const eval::RpeResult rpe = evaluate(o, [&] {
    return eval::relative_pose_error(t.ref, t.est, {.max_difference_s = o.max_difference_s, .delta_s = o.delta_s});
  });
  if (global.json) {
    nlohmann::json out{{"metric", "rpe"},   {"ref", o.ref},        {"est", o.est},
                       {"matched", rpe.matched}, {"pairs", rpe.pairs}, {"delta_s", o.delta_s},
                       {"max_difference_s", o.max_difference_s}};
    add_statistics(out, "rpe_t", "m", rpe.translation_m);
    add_statistics(out, "rpe_r", "deg", rpe.rotation_deg);
    add_statistics(out, "rpe_t", "m_per_s", rpe.translation_m_per_s);
    add_statistics(out, "rpe_r", "deg_per_s", rpe.rotation_deg_per_s);
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  std::printf("RPE of %s against %s over %g s: %zu pose pairs among %zu associated poses (within %g s)\n",
              o.est.c_str(), o.ref.c_str(), o.delta_s, rpe.pairs, rpe.matched, o.max_difference_s);
  print_statistics("translation", "m", rpe.translation_m);
  print_statistics("rotation", "deg", rpe.rotation_deg);
  print_statistics("translation per second", "m/s", rpe.translation_m_per_s);
  print_statistics("rotation per second", "deg/s", rpe.rotation_deg_per_s);
  return 0;
}

void add_trajectory_arguments(CLI::App* cmd, EvalOptions& o) {
  cmd->add_option("REF", o.ref, "reference trajectory, TUM format (timestamp tx ty tz qx qy qz qw)")->required();
  cmd->add_option("EST", o.est, "estimated trajectory, TUM format")->required();
  cmd->add_option("--max-difference", o.max_difference_s,
                  "associate an EST stamp with the nearest REF stamp less than this many seconds away "
                  "(greedy by difference, each stamp once, as TUM's associate.py)")
      ->capture_default_str();
}

}  // namespace

void add_eval_command(CLI::App& app, const GlobalOptions& global, Run& run) {
  CLI::App* cmd = app.add_subcommand("eval", "Trajectory metrics of the TUM RGB-D benchmark (ATE, RPE)");
  cmd->require_subcommand(1);

  auto ate_options = std::make_shared<EvalOptions>();
  CLI::App* ate = cmd->add_subcommand(
      "ate", "Absolute trajectory error: EST's positions rigidly aligned onto REF's (no scale), then the residuals' "
             "RMSE, mean, median, std, min and max in metres");
  add_trajectory_arguments(ate, *ate_options);
  ate->add_flag("--no-align", ate_options->no_align, "compare the positions as they are (identity alignment)");
  ate->callback([&global, &run, ate_options] { run = [&global, ate_options] { return run_ate(*ate_options, global); }; });

  auto rpe_options = std::make_shared<EvalOptions>();
  CLI::App* rpe = cmd->add_subcommand(
      "rpe", "Relative pose error over a fixed interval (TUM's evaluate_rpe.py --fixed_delta): translation (m) and "
             "rotation (deg) errors of the relative motions, and the same per second of each pair's interval");
  add_trajectory_arguments(rpe, *rpe_options);
  rpe->add_option("--delta", rpe_options->delta_s, "interval of the relative motions, seconds")->capture_default_str();
  rpe->callback([&global, &run, rpe_options] { run = [&global, rpe_options] { return run_rpe(*rpe_options, global); }; });
}

}  // namespace vkloco::cli
