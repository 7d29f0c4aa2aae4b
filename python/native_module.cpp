// trussplan._native: the engines and the command library (apps/) for the Python package in
// python/trussplan. Every result crosses as the text the command writes (plan files, the JSON of
// enumerate, score, compare and check), so the package reads exactly what the command prints.
//
// A run's engine works on a thread of its own while the calling thread, without the GIL, waits
// for it; ten times a second the caller takes the GIL back to run Python's signal handlers
// (Ctrl-C: KeyboardInterrupt) and the progress callback. Either raising stops the engine through
// the interrupt flag of its budget, as SIGINT does in the command.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "byte_size.hpp"
#include "candidate_scoring.hpp"
#include "enumeration_report.hpp"
#include "piece_spec.hpp"
#include "plan_run.hpp"
#include "plan_verdict.hpp"
#include "restructuring.hpp"
#include "term_comparison.hpp"
#include "term_list.hpp"
#include "trussplan/io/atomic_write.hpp"
#include "trussplan/io/errors.hpp"
#include "trussplan/io/facility_file.hpp"
#include "trussplan/io/plan_check.hpp"
#include "trussplan/io/plan_file.hpp"
#include "trussplan/io/summary.hpp"
#include "trussplan/io/truss_file.hpp"
#include "trussplan/search/packed_state.hpp"
#include "trussplan/search/rule_kernel.hpp"
#include "usage_error.hpp"

namespace py = pybind11;

namespace trussplan::python {
namespace {

using apps::UsageError;

/// What the Python caller asked a run to spend, and whom to tell how far it got.
struct RunSettings {
  std::optional<double> time_limit_seconds;
  std::optional<std::string> max_memory;  // "512M", or a number of bytes
  std::optional<int> threads;
  py::object progress;  // None, or progress(phase, done, total)
};

/// The engine's progress as last reported, for the waiting thread to hand to Python.
class ProgressRelay final : public ProgressObserver {
 public:
  struct Snapshot {
    std::string phase;
    std::uint64_t done = 0;
    std::uint64_t total = 0;
    std::uint64_t version = 0;
  };
  void begin(std::string_view phase, std::uint64_t total) override {
    std::lock_guard lock(mutex_);
    now_ = {std::string(phase), 0, total, now_.version + 1};
  }
  void advance(std::uint64_t done) override {
    std::lock_guard lock(mutex_);
    now_.done = done;
    ++now_.version;
  }
  void end() override {
    std::lock_guard lock(mutex_);
    now_.done = now_.total;
    ++now_.version;
  }
  Snapshot snapshot() const {
    std::lock_guard lock(mutex_);
    return now_;
  }

 private:
  mutable std::mutex mutex_;
  Snapshot now_;
};

/// One run: its budget (with the stop flag the waiting thread sets) and its progress relay.
class Run {
 public:
  explicit Run(const RunSettings& settings) : progress_callback_(settings.progress) {
    budget_.max_memory_bytes = settings.max_memory
                                   ? apps::parse_byte_size("max_memory", *settings.max_memory)
                                   : default_memory_budget();
    // The interpreter and the caller's own data are already resident: max_memory caps what the
    // run adds to them (the default, 60 % of physical memory, caps the process).
    budget_.max_resident_bytes = settings.max_memory
                                     ? current_resident_bytes(true) + budget_.max_memory_bytes
                                     : budget_.max_memory_bytes;
    if (settings.time_limit_seconds) {
      const double seconds = *settings.time_limit_seconds;
      if (!(seconds >= 0.0) || seconds > 1e9) {
        throw UsageError("time_limit " + std::to_string(seconds) +
                         ": expected a number of seconds, 0 or more (0: none)");
      }
      if (seconds > 0.0) {
        budget_.deadline = std::chrono::steady_clock::now() +
                           std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                               std::chrono::duration<double>(seconds));
      }
    }
    if (settings.threads && (*settings.threads < 0 || *settings.threads > 256)) {
      throw UsageError("threads " + std::to_string(*settings.threads) +
                       ": expected 0 (one per core) to 256");
    }
    threads_ = settings.threads.value_or(0) > 0
                   ? *settings.threads
                   : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    budget_.interrupt = &stop_;
  }

  const Budget& budget() const { return budget_; }
  int threads() const { return threads_; }
  ProgressObserver* progress() { return progress_callback_.is_none() ? nullptr : &relay_; }
  EnumerationOptions enumeration_options() {
    EnumerationOptions options;
    options.budget = budget_;
    options.threads = threads_;
    options.progress = progress();
    return options;
  }
  /// True when Ctrl-C stopped the run (the result then is the partial one).
  bool interrupted_by_signal() const { return interrupted_by_signal_; }

  /// Runs `work()` on a thread of its own and waits for it with the GIL released, polling for
  /// signals and reporting progress; rethrows what `work` threw, or what the progress callback
  /// or a signal handler other than KeyboardInterrupt's raised.
  template <typename Work>
  auto operator()(Work&& work) -> decltype(work()) {
    using Result = decltype(work());
    std::optional<Result> result;
    std::exception_ptr failure;
    std::mutex mutex;
    std::condition_variable finished;
    bool done = false;
    std::thread worker([&] {
      try {
        result.emplace(work());
      } catch (...) {
        failure = std::current_exception();
      }
      std::lock_guard lock(mutex);
      done = true;
      finished.notify_all();
    });
    while (true) {
      {
        py::gil_scoped_release release;
        std::unique_lock lock(mutex);
        finished.wait_for(lock, kPollInterval, [&] { return done; });
        if (done) break;
      }
      poll_python();
    }
    worker.join();
    if (raised_) {
      if (!raised_->matches(PyExc_KeyboardInterrupt)) throw std::move(*raised_);
      interrupted_by_signal_ = true;
    }
    if (failure) std::rethrow_exception(failure);
    report_final_progress();
    return std::move(*result);
  }

 private:
  static constexpr std::chrono::milliseconds kPollInterval{50};
  static constexpr std::chrono::milliseconds kProgressInterval{100};

  /// With the GIL held: Python's signal handlers, then the progress callback (at most every
  /// kProgressInterval, and only when the engine reported something new). Either raising
  /// stops the engine; what was raised waits in raised_ until the engine has stopped.
  void poll_python() {
    if (raised_) return;  // stopping: wait for the engine to notice
    if (PyErr_CheckSignals() != 0) {
      raised_.emplace();
      stop_ = true;
      return;
    }
    const auto now = std::chrono::steady_clock::now();
    if (progress_callback_.is_none() || now - last_report_ < kProgressInterval) return;
    const ProgressRelay::Snapshot s = relay_.snapshot();
    if (s.version == reported_version_) return;
    reported_version_ = s.version;
    last_report_ = now;
    try {
      progress_callback_(s.phase, s.done, s.total);
    } catch (py::error_already_set& e) {
      raised_.emplace(std::move(e));
      stop_ = true;
    }
  }

  /// The last state of the progress, so that a bar ends where the run did.
  void report_final_progress() {
    if (progress_callback_.is_none()) return;
    const ProgressRelay::Snapshot s = relay_.snapshot();
    if (s.version != 0) progress_callback_(s.phase, s.done, s.total);
  }

  Budget budget_;
  std::atomic<bool> stop_{false};
  int threads_ = 1;
  py::object progress_callback_;
  ProgressRelay relay_;
  std::uint64_t reported_version_ = 0;
  std::chrono::steady_clock::time_point last_report_{};
  std::optional<py::error_already_set> raised_;
  bool interrupted_by_signal_ = false;
};

/// A result for the package: the run's status word, whether Ctrl-C ended it, and its texts.
py::dict outcome(RunStatus status, const Run& run) {
  py::dict d;
  d["run_status"] = to_string(status);
  d["interrupted"] = run.interrupted_by_signal();
  return d;
}

CostWeights cost_weights(const std::string& cost) {
  try {
    return parse_cost_expression(cost);
  } catch (const CostExpressionError& e) {
    throw UsageError(std::string("cost: ") + e.what());
  }
}

Facility facility_of(const std::optional<std::string>& file) {
  return file ? io::read_facility_file(*file) : default_facility();
}

LargeFace large_face_of(const std::string& word) {
  if (word == "top") return LargeFace::Top;
  if (word == "bottom") return LargeFace::Bottom;
  throw UsageError("large_face " + word + ": expected \"top\" or \"bottom\"");
}

/// The generators' bounds as the package's message: "hexagon(0): PROBLEM".
template <typename Generate>
std::shared_ptr<Structure> generated(const std::string& call, Generate&& generate) {
  try {
    return std::make_shared<Structure>(generate());
  } catch (const ModelError& e) {
    throw UsageError(call + ": " + e.problem());
  }
}

std::optional<PieceId> piece_of(const Structure& s, const std::string& option,
                                const std::optional<std::string>& spec) {
  if (!spec) return std::nullopt;
  return apps::parse_piece_spec(s, option, *spec);
}

py::dict plan(const Structure& s, const std::string& cost, const std::string& method,
              const std::optional<std::string>& first,
              const std::optional<std::string>& facility_file, const RunSettings& settings) {
  const CostWeights weights = cost_weights(cost);
  const CostEvaluator costs(s, facility_of(facility_file));
  Run run(settings);
  PlanOptions options;
  options.method = apps::choose_plan_method("method", method, weights, s);
  options.weights = weights;
  options.first_piece = piece_of(s, "first", first);
  options.budget = run.budget();
  options.progress = run.progress();
  options.threads = run.threads();
  const apps::AssemblyPlanRun planned =
      run([&] { return apps::plan_with_greedy_comparison(s, costs, options); });
  py::dict d = outcome(planned.result.run_status, run);
  d["text"] = apps::plan_file_text(s, costs, weights, planned.result,
                                   planned.greedy ? &*planned.greedy : nullptr);
  return d;
}

py::dict enumerate_states(const Structure& s, const std::optional<std::string>& first,
                          bool reachable, const RunSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  Run run(settings);
  EnumerationOptions options = run.enumeration_options();
  options.first_piece = piece_of(s, "first", first);
  CanonicalPasses canonical;
  canonical.reachable = reachable;
  const apps::EnumerationReport report = run(
      [&] { return apps::enumerate_structure(s, options, first.value_or(""), start, canonical); });
  py::dict d = outcome(report.status, run);
  d["text"] = apps::enumeration_json(report).dump();
  return d;
}

py::dict check(const std::string& text, const std::string& source) {
  // The replay recomputes every cost (a stability analysis per task): without the GIL.
  nlohmann::ordered_json verdict;
  {
    py::gil_scoped_release release;
    const io::PlanDocument plan = io::read_plan_string(text, source);
    const io::PlanVerdict checked = io::check_plan(plan);
    std::optional<apps::PlanEnd> end;
    if (!checked.violation) end = apps::plan_end(plan);
    verdict = apps::verdict_json(source, plan, checked, end);
  }
  py::dict d;
  d["text"] = verdict.dump();
  return d;
}

py::dict score(const std::vector<std::string>& specs, const std::string& terms, bool dead_ends,
               const std::string& large_face, const std::optional<std::string>& facility_file,
               double candidate_time_limit, const std::optional<std::string>& candidate_max_memory,
               const RunSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  apps::ScoreBatchOptions options;
  options.terms = apps::parse_term_list("terms", terms);
  const LargeFace large = large_face_of(large_face);
  std::vector<apps::Candidate> candidates;
  for (const std::string& spec : specs)
    apps::add_candidates(spec, large, candidates);
  options.dead_ends = dead_ends;
  options.facility = facility_of(facility_file);
  if (!(candidate_time_limit >= 0.0)) {
    throw UsageError("candidate_time_limit: expected a number of seconds, 0 or more (0: none)");
  }
  options.candidate_time_limit = candidate_time_limit;
  if (candidate_max_memory) {
    options.candidate_max_memory_bytes =
        apps::parse_byte_size("candidate_max_memory", *candidate_max_memory);
  }
  Run run(settings);
  options.overall = run.budget();
  options.threads = run.threads();
  const apps::ScoreBatch batch =
      run([&] { return apps::score_candidates(candidates, options, run.progress()); });
  if (batch.internal_error) throw std::runtime_error("a candidate failed with an internal error");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  py::dict d = outcome(options.overall.check_time(), run);
  d["text"] = apps::scores_json(batch.rows, options.terms, batch.threads, seconds).dump();
  d["csv"] = apps::scores_csv(batch.rows, options.terms);
  return d;
}

py::dict compare(const Structure& s, const std::string& terms, const std::string& pareto,
                 const std::optional<std::string>& first,
                 const std::optional<std::string>& facility_file, const RunSettings& settings) {
  apps::ComparisonRequest request;
  request.terms = apps::parse_term_list("terms", terms);
  const std::vector<CostTerm> pair = apps::parse_term_list("pareto", pareto);
  if (pair.size() != 2) {
    throw UsageError("pareto " + pareto +
                     ": expected two different terms, e.g. rotation,translation");
  }
  request.pareto = {pair[0], pair[1]};
  const CostEvaluator costs(s, facility_of(facility_file));
  request.first_piece = piece_of(s, "first", first);
  request.first_text = first.value_or("");
  Run run(settings);
  request.enumeration = run.enumeration_options();
  const apps::TermComparison comparison =
      run([&] { return apps::compare_terms(s, costs, request); });
  py::dict d = outcome(comparison.status, run);
  d["infeasible"] = comparison.infeasible;
  d["stopped_before_plans"] = comparison.stopped_before_plans;
  d["text"] = comparison.json.is_null() ? std::string("null") : comparison.json.dump();
  d["table"] = comparison.text;
  py::list files;
  for (const auto& [name, text] : comparison.plan_files)
    files.append(py::make_tuple(name, text));
  d["plan_files"] = files;
  return d;
}

/// The restructuring planner of `s` under `cost`, its fixture named by `fixture` (or
/// `fixture_default`), given to `body(session)` on the run's thread.
template <typename Body>
py::dict restructure(const Structure& s, const CostWeights& weights, const Facility& facility,
                     const std::optional<std::string>& fixture, PieceId fixture_default,
                     const RunSettings& settings, Body&& body) {
  const CostEvaluator costs(s, facility);
  Run run(settings);
  const PieceId named = piece_of(s, "fixture", fixture).value_or(kNone);
  const std::pair<PlanResult, std::string> planned = run([&] {
    return apps::with_restructure_planner(s, costs, weights, run.budget(), named, fixture_default,
                                          [&](auto& session) { return body(session); });
  });
  py::dict d = outcome(planned.first.run_status, run);
  d["text"] = planned.second;
  return d;
}

py::dict disassemble(const Structure& s, const std::string& cost,
                     const std::optional<std::string>& fixture,
                     const std::optional<std::string>& facility_file, const RunSettings& settings) {
  const CostWeights weights = cost_weights(cost);
  return restructure(
      s, weights, facility_of(facility_file), fixture, kNone, settings, [&](auto& session) {
        session.require_fixture_can_hold_the_truss();
        const PlanResult r = session.planner.disassemble(session.fixture, session.budget);
        return std::pair(r, apps::plan_file_text(s, session.costs, weights, r));
      });
}

py::dict repair(const Structure& s, const std::string& strut, const std::string& cost,
                const std::optional<std::string>& fixture,
                const std::optional<std::string>& facility_file, const RunSettings& settings) {
  const CostWeights weights = cost_weights(cost);
  const StrutId id = apps::parse_strut(s, "strut", strut);
  return restructure(
      s, weights, facility_of(facility_file), fixture, kNone, settings, [&](auto& session) {
        session.require_fixture_can_hold_the_truss();
        apps::RepairRun r = apps::repair_strut(session, id);
        std::string text = r.file_text.empty()
                               ? apps::plan_file_text(s, session.costs, weights, r.result)
                               : r.file_text;
        return std::pair(std::move(r.result), std::move(text));
      });
}

/// Resumes from a plan's text (`plan_text`, read as `plan_source`) after `steps` tasks, or from
/// `structure` with a state file or installed pieces. `cost` and `facility` default to the
/// plan's.
py::dict resume(std::shared_ptr<Structure> structure, const std::vector<std::string>& installed,
                const std::optional<std::string>& state,
                const std::optional<std::string>& plan_text, const std::string& plan_source,
                std::optional<int> steps, const std::optional<std::string>& cost,
                const std::optional<std::string>& fixture,
                const std::optional<std::string>& facility_file, const RunSettings& settings) {
  const int sources = (plan_text ? 1 : 0) + (state ? 1 : 0) + (installed.empty() ? 0 : 1);
  if (sources != 1) throw UsageError("give one of state=FILE, installed=[PIECE, ...] or plan=PLAN");
  if (steps && !plan_text) throw UsageError("steps counts the tasks of plan=PLAN");
  if (steps && *steps < 0)
    throw UsageError("steps " + std::to_string(*steps) + ": expected 0 or more");
  const apps::StartingPoint start =
      plan_text ? apps::starting_point_from_plan(io::read_plan_string(*plan_text, plan_source),
                                                 plan_source, steps)
                : apps::starting_point_from_pieces(std::move(structure), state.value_or(""),
                                                   installed, "installed");
  const Structure& s = *start.structure;
  const CostWeights weights = cost_weights(cost.value_or(start.cost.value_or("rotation")));
  const Facility facility =
      start.facility && !facility_file ? *start.facility : facility_of(facility_file);
  return restructure(s, weights, facility, fixture, start.fixture, settings, [&](auto& session) {
    const PieceId chosen = apps::resume_fixture(session, start, "fixture", fixture.value_or(""));
    const PlanResult r =
        session.planner.resume(start.installed, start.previous, chosen, session.budget);
    return std::pair(r, apps::plan_file_text(s, session.costs, weights, r));
  });
}

std::shared_ptr<Structure> from_nodes(const std::vector<std::tuple<int, int, std::string>>& nodes,
                                      const std::string& name, const std::string& notes) {
  std::vector<Node> built;
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const auto& [i, j, layer] = nodes[k];
    if (layer != "top" && layer != "bottom") {
      throw UsageError("nodes[" + std::to_string(k) +
                       "].layer: expected \"top\" or \"bottom\", got \"" + layer + "\"");
    }
    built.push_back({Cell{i, j}, layer == "top" ? Layer::Top : Layer::Bottom});
  }
  StructureOptions options;
  options.name = name;
  options.notes = notes;
  try {
    return std::make_shared<Structure>(Structure::build(std::move(built), options));
  } catch (const ModelError& e) {
    throw UsageError("nodes: " + e.item() + ": " + e.problem());
  }
}

void register_errors(py::module_& m) {
  // Inputs: ValueError with the command's one-line message. An outcome with an exit code of its
  // own (no assembly at all): CommandFailure(message, exit code), which the package turns into
  // its exception.
  static py::exception<apps::CommandFailure> command_failure(m, "CommandFailure");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const apps::CommandFailure& e) {
      PyErr_SetObject(command_failure.ptr(),
                      py::make_tuple(io::single_line(e.what()), static_cast<int>(e.code())).ptr());
    } catch (const UsageError& e) {
      PyErr_SetString(PyExc_ValueError, io::single_line(e.what()).c_str());
    } catch (const io::InputError& e) {
      PyErr_SetString(PyExc_ValueError, io::single_line(e.what()).c_str());
    } catch (const StateTooWide& e) {
      PyErr_SetString(PyExc_ValueError, io::single_line(e.what()).c_str());
    } catch (const io::OutputError& e) {
      PyErr_SetString(PyExc_OSError, io::single_line(e.what()).c_str());
    }
  });
}

}  // namespace
}  // namespace trussplan::python

PYBIND11_MODULE(_native, m) {
  using namespace trussplan;
  using namespace trussplan::python;
  namespace py = pybind11;
  m.doc() = "The compiled core of the trussplan package: use `import trussplan`.";
  register_errors(m);

  py::class_<RunSettings>(m, "RunSettings")
      .def(py::init<std::optional<double>, std::optional<std::string>, std::optional<int>,
                    py::object>(),
           py::arg("time_limit") = py::none(), py::arg("max_memory") = py::none(),
           py::arg("threads") = py::none(), py::arg("progress") = py::none());

  py::class_<Structure, std::shared_ptr<Structure>>(m, "Structure")
      .def_static("from_file",
                  [](const std::string& path) {
                    return std::make_shared<Structure>(io::read_truss_file(path));
                  })
      .def_static("from_json",
                  [](const std::string& text, const std::string& source) {
                    return std::make_shared<Structure>(io::read_truss_string(text, source));
                  })
      .def_static("hexagon",
                  [](int rings, const std::string& face) {
                    return generated("hexagon(" + std::to_string(rings) + ")",
                                     [&] { return generate::hexagon(rings, large_face_of(face)); });
                  })
      .def_static(
          "parallelogram",
          [](int width, int length, const std::string& face) {
            return generated(
                "parallelogram(" + std::to_string(width) + ", " + std::to_string(length) + ")",
                [&] { return generate::parallelogram(width, length, large_face_of(face)); });
          })
      .def_static("triangle",
                  [](int side, const std::string& face) {
                    return generated("triangle(" + std::to_string(side) + ")",
                                     [&] { return generate::triangle(side, large_face_of(face)); });
                  })
      .def_static("from_nodes", &from_nodes)
      .def_property_readonly("name", &Structure::name)
      .def_property_readonly("task_count", &Structure::task_count)
      .def("info_json", [](const Structure& s) { return io::summary_json(s).dump(); })
      .def("truss_json", [](const Structure& s) { return io::write_truss_json(s); });

  m.def("plan", &plan);
  m.def("enumerate", &enumerate_states);
  m.def("check", &check);
  m.def("score", &score);
  m.def("compare", &compare);
  m.def("disassemble", &disassemble);
  m.def("repair", &repair);
  m.def("resume", &resume);
  m.def("read_plan", [](const std::string& text, const std::string& source) {
    io::read_plan_string(text, source);
  });
  m.def("write_file", [](const std::string& path, const std::string& text) {
    io::write_file_atomically(path, text);
  });
  m.def("rule_kernel", [] { return std::string(to_string(active_rule_kernel())); });
  m.def("cost_units", [] {
    py::dict units;
    for (CostTerm t : kAllCostTerms)
      units[to_string(t)] = unit_of(t);
    return units;
  });
}
