// sweep.csv, sweep.json and the plots, from plan.json and the point directories.
#include <cstdio>
#include <optional>
#include <sstream>

#include "app/outputs/output_file.h"
#include "app/report/report.h"
#include "app/run/run.h"
#include "app/run/run_common.h"
#include "app/sweep/sweep_expr.h"
#include "app/sweep/sweep_files.h"
#include "app/sweep/sweep_run.h"
#include "core/input_error.h"

namespace quadsim::app {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

// Longer indices than this (into a summary's array) cannot be an element, and would overflow stoul.
constexpr std::size_t kMaxIndexDigits = 10;

// A summary key: the key itself, else a dotted path into nested objects and lists.
const Json* lookup(const Json& summary, const std::string& key) {
  if (summary.contains(key)) return &summary[key];
  const Json* node = &summary;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) {
    if (node->is_object() && node->contains(part)) {
      node = &(*node)[part];
    } else if (node->is_array() && !part.empty() && part.size() < kMaxIndexDigits &&
               part.find_first_not_of("0123456789") == std::string::npos && std::stoul(part) < node->size()) {
      node = &(*node)[std::stoul(part)];
    } else {
      return nullptr;
    }
  }
  return node;
}

std::optional<Value> criterion_value(const Json* v) {
  if (!v) return std::nullopt;
  if (v->is_boolean()) return Value(v->get<bool>());
  if (v->is_number()) return Value(v->get<double>());
  if (v->is_string()) return Value(v->get<std::string>());
  return std::nullopt;
}

std::string csv_field(const Json& v) {
  if (v.is_null()) return "";
  std::string text = v.is_string() ? v.get<std::string>() : v.dump();
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

}  // namespace

int aggregate_sweep(const fs::path& out_dir, bool quiet) {
  const Json plan = load_plan(out_dir);
  const std::vector<std::string> axes = plan.value("axes", std::vector<std::string>{});
  const std::vector<std::string> metrics = plan.value("metrics", std::vector<std::string>{});
  const std::string success_text = plan.value("success", std::string());
  std::optional<Criterion> criterion;
  if (!success_text.empty()) {
    try {
      criterion = Criterion::parse(success_text);
    } catch (const CriterionError& e) {
      throw input_error((out_dir / kPlanFile).string(), "success", "'" + success_text + "': " + e.what());
    }
  }

  Json points = Json::array();
  int done = 0, ok = 0, failed = 0, succeeded = 0, missing = 0, damaged = 0;
  for (const Json& p : plan["points"]) {
    const std::string id = p["id"];
    const PointRead read = read_point(out_dir, p);
    // Whole JSON of the wrong shape was written by hand, not cut short: bad input, not a result.
    if (!read.bad_input.empty()) throw InputError(read.bad_input);
    const bool is_done = read.state == PointState::kDone || read.state == PointState::kRetry;
    const Json* record = is_done ? &read.record : nullptr;
    const std::optional<Json>& summary = read.summary;
    Json row;
    row["index"] = p["index"];
    row["id"] = id;
    Json values = Json::object();
    for (std::size_t a = 0; a < axes.size(); ++a) values[axes[a]] = p["values"][a];
    row["values"] = values;
    row["seed"] = p["seed"];
    row["status"] = is_done                                    ? (*record)["status"]
                    : read.state == PointState::kDamaged       ? Json("damaged")
                    : read.state == PointState::kInterrupted   ? Json("interrupted")
                                                               : Json("missing");
    row["exit_code"] = is_done ? (*record)["exit_code"] : Json(nullptr);
    row["wall_s"] = is_done ? (*record)["wall_s"] : Json(nullptr);
    row["slurm_job_id"] = is_done ? record->value("slurm_array_job_id", Json(nullptr)) : Json(nullptr);
    row["slurm_array_task_id"] = is_done ? record->value("slurm_array_task_id", Json(nullptr)) : Json(nullptr);
    std::string reason = is_done ? (*record)["reason"].get<std::string>() : read.damage;
    if (read.state == PointState::kDamaged) {
      ++damaged;
      std::fprintf(stderr, "sweep: warning: point %s is damaged: %s; the next sweep into %s runs it again\n", id.c_str(),
                   read.damage.c_str(), out_dir.c_str());
    }
    Json metric_values = Json::object();
    for (const auto& m : metrics) {
      const Json* v = summary ? lookup(*summary, m) : nullptr;
      metric_values[m] = v ? *v : Json(nullptr);
    }
    row["metrics"] = metric_values;
    bool success = false;
    if (is_done) {
      ++done;
      const bool exited_ok = (*record)["exit_code"] == 0;
      ok += exited_ok;
      failed += !exited_ok;
      if (!criterion) {
        success = exited_ok;
      } else if (summary) {
        try {
          success = criterion->evaluate([&](const std::string& key) { return criterion_value(lookup(*summary, key)); });
        } catch (const CriterionError& e) {
          reason += std::string(reason.empty() ? "" : "; ") + "success criterion: " + e.what();
        }
      }
    } else {
      ++missing;
    }
    succeeded += success;
    row["success"] = success;
    row["reason"] = reason;
    points.push_back(row);
  }

  Json sweep;
  sweep["sweep_file"] = plan["sweep_file"];
  sweep["base"] = plan["base"];
  sweep["planned_by"] = plan.value("quadsim_revision", "");
  sweep["aggregated_by"] = git_revision();
  sweep["axes"] = axes;
  sweep["metrics"] = metrics;
  sweep["success_criterion"] = success_text;
  sweep["plot_metric"] = plan.value("plot_metric", std::string());
  sweep["counts"] = {{"points", plan["points"].size()}, {"done", done}, {"exit_ok", ok}, {"failed", failed},
                     {"succeeded", succeeded}, {"not_done", missing}, {"damaged", damaged}};
  sweep["points"] = points;
  write_file_atomically(out_dir / "sweep.json", sweep.dump(1) + "\n");

  std::string csv = "index,id";
  for (const auto& a : axes) csv += "," + csv_field(a);
  csv += ",seed,status,exit_code,success,wall_s,slurm_job_id,slurm_array_task_id";
  for (const auto& m : metrics) csv += "," + csv_field(m);
  csv += ",reason\n";
  for (const Json& row : points) {
    csv += csv_field(row["index"]) + "," + csv_field(row["id"]);
    for (const auto& a : axes) csv += "," + csv_field(row["values"][a]);
    for (const char* k : {"seed", "status", "exit_code", "success", "wall_s", "slurm_job_id", "slurm_array_task_id"})
      csv += "," + csv_field(row[k]);
    for (const auto& m : metrics) csv += "," + csv_field(row["metrics"][m]);
    csv += "," + csv_field(row["reason"]) + "\n";
  }
  write_file_atomically(out_dir / "sweep.csv", csv);

  // The plots are this table's alone: a stale one (a metric now without numbers) must not stay in the report.
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out_dir, ec)) {
    const std::string name = e.path().filename().string();
    const std::string ext = e.path().extension().string();
    if (name.rfind("sweep_", 0) == 0 && (ext == ".png" || ext == ".svg") && e.is_regular_file(ec)) fs::remove(e.path(), ec);
  }
  const std::string problem =
      run_plot_script("plot_sweep.py", out_dir, fs::path(plan.value("sweep_file", std::string("sweep"))).filename().string() +
                                                    " @ " + git_revision());
  if (!problem.empty()) std::fprintf(stderr, "sweep: warning: no plots: %s\n", problem.c_str());
  write_sweep_report(out_dir, sweep);
  if (!quiet)
    std::fprintf(stderr, "sweep: %d of %zu points done (%d exited non-zero, %d succeeded, %d not done, %d of them damaged); %s\n",
                 done, plan["points"].size(), failed, succeeded, missing, damaged, (out_dir / "sweep_report.html").c_str());
  return done;
}

}  // namespace quadsim::app
