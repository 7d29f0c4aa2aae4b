// `trussplan serve`: a local web viewer (docs/viewer.md). An HTTP server on 127.0.0.1 answers a
// JSON API (the truss, a plan, the ranked next tasks at any state with their exact cost-to-go) and
// serves the page built from web/ at build time: the truss growing strut by strut in 3D, the 2D
// grid beside it and the interactive menu with undo. SIGINT or SIGTERM stops it.
#include <fmt/format.h>
#include <httplib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>

#include "plan_common.hpp"
#include "run_control.hpp"
#include "structure_source.hpp"
#include "subcommands.hpp"
#include "trussplan/io/errors.hpp"
#include "trussplan/io/plan_file.hpp"
#include "trussplan/search/advisor.hpp"
#include "viewer_json.hpp"

#ifndef TRUSSPLAN_WEB_DIR
#define TRUSSPLAN_WEB_DIR ""
#endif

namespace trussplan::apps {
namespace {

using nlohmann::ordered_json;

/// The page an installed trussplan serves (cmake --install puts it in share/trussplan/web beside
/// bin/), else the one this build made.
std::string default_web_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed =
        exe.parent_path().parent_path() / "share" / "trussplan" / "web";
    if (std::filesystem::is_regular_file(installed / "index.html", ec)) return installed.string();
  }
  return TRUSSPLAN_WEB_DIR;
}

/// Request bodies larger than this get 413; a task sequence of the largest truss is far smaller.
constexpr std::size_t kMaxBodyBytes = 64 * 1024;

struct ServeOptions {
  StructureSource source;
  RunControl control;
  CostOptions cost;
  std::string plan_file;
  std::string host = "127.0.0.1";
  int port = 8080;
  std::string web_dir = default_web_dir();
};

std::string json_error(const std::string& message) {
  return ordered_json{{"error", message}}.dump();
}

const char* status_word(int status) {
  switch (status) {
    case 400:
      return "bad request";
    case 404:
      return "unknown route";
    case 405:
      return "method not allowed";
    case 413:
      return "request body too large";
    case 422:
      return "unprocessable request";
    case 503:
      return "the server is stopping";
    default:
      return status >= 500 ? "internal error" : "request refused";
  }
}

/// Runs `body` for a response: its JSON with 200, or the error it throws as {"error": ...}.
template <typename Body>
void respond(httplib::Response& res, Body&& body) {
  try {
    res.set_content(body().dump(), "application/json");
  } catch (const ApiError& e) {
    res.status = e.status();
    res.set_content(json_error(io::single_line(e.what())), "application/json");
  } catch (const AdvisorStopped& e) {
    res.status = 503;
    res.set_content(json_error(e.what()), "application/json");
  }
}

/// The plan the viewer shows: tasks with struts, costs, cumulative strut counts and the total.
ordered_json plan_view_json(const Structure& s, const CostEvaluator& costs,
                            const CostWeights& weights, const std::vector<PlannedTask>& tasks,
                            const std::string& source, const std::string& status) {
  std::vector<ordered_json> list = tasks_json(s, tasks);
  const double total = add_task_costs(s, costs, weights, tasks, list);
  ordered_json out;
  out["source"] = source;
  out["status"] = status;
  out["cost"] = weights.expression;
  out["objective"] = io::number_or_null(total);
  std::size_t struts = 0;
  auto& cumulative = out["struts_after_step"] = ordered_json::array({0});
  for (const ordered_json& t : list) {
    struts += t["struts"].size();
    cumulative.push_back(struts);
  }
  out["tasks"] = std::move(list);
  return out;
}

template <int W>
ordered_json options_json(const Structure& s, const CostEvaluator& costs,
                          const CostWeights& weights, TaskAdvisor<W>& advisor,
                          const std::vector<PlannedTask>& done, const Budget& budget) {
  if (const auto v = advisor.find_violation(done)) {
    throw ApiError(422, fmt::format("unknown state: task {} is infeasible: {}", v->step,
                                    io::single_line(v->problem)));
  }
  ordered_json out;
  std::vector<ordered_json> done_list = tasks_json(s, done);
  out["cost_so_far"] = io::number_or_null(add_task_costs(s, costs, weights, done, done_list));
  out["step"] = done.size();
  out["complete"] = advisor.complete(done);
  const CostToGoBounds to_go = advisor.cost_to_go_bounds(done, budget);
  out["cost_to_go"] = io::number_or_null(to_go.best);
  out["cost_to_go_bound"] = io::number_or_null(to_go.bound);
  out["proven"] = to_go.proven();
  out["dead_end"] = !out["complete"].get<bool>() && !std::isfinite(to_go.bound);
  auto& options = out["options"] = ordered_json::array();
  AssemblyReplay replay(s);
  for (const PlannedTask& t : done)
    replay.install(t.piece);
  for (const TaskOption& o : advisor.options(done, budget)) {
    ordered_json j = next_task_json(s, replay, o.task, done.size() + 1);
    j["immediate"] = io::number_or_null(o.immediate);
    j["cost_to_go"] = io::number_or_null(o.cost_to_go);
    j["cost_to_go_bound"] = io::number_or_null(o.cost_to_go_bound);
    j["proven"] = o.proven();
    j["total"] = io::number_or_null(o.total());
    j["dead_end"] = o.dead_end;
    options.push_back(std::move(j));
  }
  out["tasks"] = std::move(done_list);
  return out;
}

/// What the routes ask the advisor, behind one lock (it builds its tables lazily).
struct Advice {
  /// The /api/options answer for a task sequence.
  std::function<ordered_json(const std::vector<PlannedTask>&)> options;
  /// The session as a plan file (status partial until it is complete).
  std::function<ordered_json(const std::vector<PlannedTask>&)> plan_file;
};

/// The server's routes; blocks until `stop` is set (a signal) or listening fails.
ExitCode serve(const ServeOptions& options, const Structure& s, const Advice& advice,
               const std::string& plan_body, const std::atomic<bool>* stop) {
  const std::string structure_body = structure_json(s).dump();
  std::mutex advisor_mutex;  // one request at a time asks the advisor
  httplib::Server server;
  server.set_payload_max_length(16 * kMaxBodyBytes);  // beyond it httplib answers 413 itself

  const auto not_allowed = [](const std::string& allowed) {
    return [allowed](const httplib::Request& req, httplib::Response& res) {
      res.status = 405;
      res.set_header("Allow", allowed);
      res.set_content(json_error(req.method + " " + req.path + ": use " + allowed),
                      "application/json");
    };
  };
  const auto read_tasks = [&s](const httplib::Request& req) {
    if (req.body.size() > kMaxBodyBytes) {
      throw ApiError(413, fmt::format("request body of {} bytes: the limit is {}", req.body.size(),
                                      kMaxBodyBytes));
    }
    return parse_task_sequence(s, req.body);
  };

  server.Get("/api/structure", [&](const httplib::Request&, httplib::Response& res) {
    res.set_content(structure_body, "application/json");
  });
  server.Get("/api/plan", [&](const httplib::Request&, httplib::Response& res) {
    res.set_content(plan_body, "application/json");
  });
  server.Post("/api/options", [&](const httplib::Request& req, httplib::Response& res) {
    respond(res, [&] {
      const std::vector<PlannedTask> done = read_tasks(req);
      const std::lock_guard<std::mutex> lock(advisor_mutex);
      return advice.options(done);
    });
  });
  // The session as a plan file that `trussplan check` accepts.
  server.Post("/api/plan-file", [&](const httplib::Request& req, httplib::Response& res) {
    respond(res, [&] {
      const std::vector<PlannedTask> done = read_tasks(req);
      const std::lock_guard<std::mutex> lock(advisor_mutex);
      return advice.plan_file(done);
    });
  });
  server.Post("/api/structure", not_allowed("GET"));
  server.Post("/api/plan", not_allowed("GET"));
  server.Get("/api/options", not_allowed("POST"));
  server.Get("/api/plan-file", not_allowed("POST"));

  const std::filesystem::path web_dir = options.web_dir;
  std::error_code ec;
  const bool have_page =
      !options.web_dir.empty() && std::filesystem::is_regular_file(web_dir / "index.html", ec);
  if (have_page) {
    server.set_mount_point("/", options.web_dir);
  } else {
    server.Get("/", [](const httplib::Request&, httplib::Response& res) {
      res.set_content(
          "<!doctype html><title>trussplan</title><p>The viewer page was not built "
          "(configure with TRUSSPLAN_WEB=ON and npm installed), or --web-dir names no folder "
          "with an index.html. The JSON API is at /api/structure, /api/plan and /api/options.",
          "text/html");
    });
  }
  server.set_error_handler(
      httplib::Server::HandlerWithResponse([](const httplib::Request& req, httplib::Response& res) {
        if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
        std::string message = status_word(res.status);
        if (res.status == 404) message += ": " + req.method + " " + req.path;
        res.set_content(json_error(message), "application/json");
        return httplib::Server::HandlerResponse::Handled;
      }));
  server.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
        std::string message = "internal error";
        try {
          if (ep) std::rethrow_exception(ep);
        } catch (const std::exception& e) {
          message += std::string(": ") + e.what();
        } catch (...) {
        }
        res.status = 500;
        res.set_content(json_error(io::single_line(message)), "application/json");
      });

  int port = options.port;
  if (port == 0) {
    port = server.bind_to_any_port(options.host);
    if (port < 0) port = 0;
  } else if (!server.bind_to_port(options.host, port)) {
    port = 0;
  }
  if (port <= 0) {
    throw CommandFailure(ExitCode::kOutput,
                         fmt::format("cannot listen on {}:{} (in use, or no such address)",
                                     options.host, options.port));
  }
  const std::string host =
      options.host.find(':') != std::string::npos ? "[" + options.host + "]" : options.host;
  std::cout << fmt::format("serving {} ({} tasks) on http://{}:{}/ (Ctrl-C stops)\n",
                           s.name().empty() ? "the truss" : s.name(), s.task_count(), host, port)
            << std::flush;
  if (!have_page) std::cout << "no viewer page: serving the JSON API only\n" << std::flush;

  std::atomic<bool> listening_ended{false};
  std::thread listener([&] {
    server.listen_after_bind();
    listening_ended.store(true);
  });
  while (!listening_ended.load() && !(stop && stop->load()))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  server.stop();
  listener.join();
  std::cout << "stopped\n";
  return ExitCode::kSuccess;
}

ExitCode run_serve(const ServeOptions& options) {
  if (options.port < 0 || options.port > 65535)
    throw UsageError(fmt::format("--port {}: give 0 (any free port) to 65535", options.port));
  std::shared_ptr<const Structure> structure;
  std::optional<io::PlanDocument> plan;
  CostOptions cost = options.cost;
  if (!options.plan_file.empty()) {
    plan = io::read_plan_file(options.plan_file);
    if (plan->scenario.kind != PlanKind::Assembly || !plan->scenario.start.empty())
      throw io::InputError(options.plan_file, "scenario", "serve shows assembly plans only");
    if (const auto v = find_violation(*plan->structure, plan->tasks, plan->scenario)) {
      throw io::InputError(options.plan_file, fmt::format("tasks[{}]", v->step - 1),
                           "the plan breaks a rule: " + v->problem);
    }
    structure = plan->structure;
    if (!options.cost.cost_given()) cost.cost = plan->weights.expression;
  } else {
    structure = std::make_shared<const Structure>(options.source.load());
  }
  const Structure& s = *structure;
  const CostWeights weights = cost.weights();
  const Facility facility =
      plan && options.cost.facility_file.empty() ? plan->facility : cost.facility();
  const CostEvaluator costs(s, facility);
  const Budget budget = options.control.budget();
  const std::unique_ptr<ProgressObserver> progress = options.control.progress();
  // With one state word the advisor's tables have no deadline: --time-limit bounds the start-up
  // only. Past one word every answer is new searches, and each gets --time-limit from its start.
  Budget advice_budget;
  advice_budget.max_memory_bytes = budget.max_memory_bytes;
  advice_budget.max_resident_bytes = budget.max_resident_bytes;
  advice_budget.interrupt = budget.interrupt;
  const bool searches = StateLayout(s).word_count() > 1;
  const auto answer_budget = [&] {
    return searches ? options.control.with_deadline_from_now(advice_budget) : advice_budget;
  };

  return with_completable_states(
      options.control, s, budget, progress.get(),
      [&](auto words, const auto& rules, const auto* backward) -> ExitCode {
        constexpr int W = decltype(words)::value;
        std::unique_ptr<TaskAdvisor<W>> made =
            backward != nullptr ? std::make_unique<TaskAdvisor<W>>(rules, *backward, costs, weights,
                                                                   options.control.threads())
                                : std::make_unique<TaskAdvisor<W>>(rules, costs, weights);
        TaskAdvisor<W>& advisor = *made;
        std::string plan_body;
        try {
          if (plan) {
            plan_body =
                plan_view_json(s, costs, weights, plan->tasks, options.plan_file, plan->status)
                    .dump();
          } else {
            const AdvisedCompletion best = advisor.best_completion({}, budget);
            const std::string status = best.tasks.empty() ? "infeasible"
                                       : best.proven      ? "optimal"
                                                          : "best found in --time-limit";
            plan_body = plan_view_json(s, costs, weights, best.tasks,
                                       best.proven ? "optimal" : "search", status)
                            .dump();
          }
        } catch (const AdvisorStopped& e) {
          std::cout << "stopped while planning: " << to_string(e.status()) << "\n";
          return RunControl::exit_code(e.status());
        }
        Advice advice;
        advice.options = [&](const std::vector<PlannedTask>& done) {
          return options_json(s, costs, weights, advisor, done, answer_budget());
        };
        advice.plan_file = [&](const std::vector<PlannedTask>& done) {
          // A session part-way is a partial plan, which `check` replays and `resume --plan`
          // completes.
          const PlanResult result =
              interactive_plan(s, costs, weights, done, advisor.complete(done),
                               advisor.cost_to_go_bounds({}, answer_budget()).bound);
          return io::plan_json(s, costs, weights, result);
        };
        return serve(options, s, advice, plan_body, advice_budget.interrupt);
      });
}

}  // namespace

Subcommand add_serve_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "serve",
      "A local web viewer: the truss growing strut by strut in 3D, the grid, and the "
      "interactive menu with exact cost-to-go (docs/viewer.md)");
  auto options = std::make_shared<ServeOptions>();
  options->source.add_options(*command);
  options->control.add_options(*command);
  options->cost.add_options(*command);
  command->add_option("--plan", options->plan_file,
                      "Show this plan file (its truss, facility and cost) instead of the optimum");
  command->add_option("--port", options->port, "TCP port; 0 picks a free one")
      ->capture_default_str();
  command
      ->add_option("--host", options->host,
                   "Address to listen on (anything but 127.0.0.1 exposes the server)")
      ->capture_default_str();
  command->add_option("--web-dir", options->web_dir,
                      "Folder of the built page (default: the installed share/trussplan/web, else "
                      "the build's web/)");
  return {command, [options] { return run_serve(*options); }};
}

}  // namespace trussplan::apps
