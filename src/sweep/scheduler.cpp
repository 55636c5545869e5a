#include "grainflow/sweep/scheduler.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "grainflow/core/input_error.hpp"
#include "grainflow/core/stop_request.hpp"
#include "grainflow/sweep/record_parts.hpp"
#include "grainflow/sweep/results_database.hpp"
#include "grainflow/sweep/run_watch.hpp"

namespace grainflow {

namespace {

std::string describe(const SweepJob& j) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "I=%g K=%g N=%zu seed=%llu", j.spec.inertial_number, j.spec.softness, j.spec.n,
                static_cast<unsigned long long>(j.spec.seed));
  return buf;
}

nlohmann::json run_job(const SweepJob& job, int threads, const std::string& checkpoint, double interval,
                       std::atomic<double>* progress, RunCounters* counters, double& wall) {
  ShearRunSpec spec = job.spec;
  spec.progress = progress;
  spec.counters = counters;
  spec.threads = threads;
  spec.checkpoint = checkpoint;
  spec.checkpoint_interval_s = interval;
  nlohmann::json rec = {{"parameters", job_parameters(job.spec)},
                        {"cost", {{"predicted_particle_steps", job.predicted_cost}, {"threads", threads}}}};
  const auto t0 = std::chrono::steady_clock::now();
  try {
    nlohmann::json result = run_shear(spec);
    // a tiled packing's preparation moved the tile's grains only
    rec["cost"]["measured_particle_steps"] =
        particle_steps(static_cast<double>(spec.n), static_cast<double>(spec.preparation_grains()),
                       result["preparation"].value("steps", 0.0), result["steps"].get<double>());
    rec["status"] = "completed";
    // the entry holds its parameters once, at its top (they are the run record's own)
    result.erase("parameters");
    rec["result"] = std::move(result);
  } catch (const RunInterrupted& e) {  // stopped by a signal: not a result; resumes next time
    rec["status"] = "interrupted";
    rec["error"] = e.what();
  } catch (const std::exception& e) {  // input or numerical failure: recorded, the sweep goes on
    rec["status"] = "failed";
    rec["error"] = e.what();
  }
  wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rec["cost"]["wall_s"] = wall;
  return rec;
}

}  // namespace

std::string checkpoint_path(const std::string& dir, const std::string& key) {
  return dir + "/" + key_hash(key) + ".cbor";
}

std::string checkpoint_dir(const SweepOptions& opt) {
  return opt.checkpoint_dir.empty() ? opt.db_path + ".checkpoints" : opt.checkpoint_dir;
}

SweepReport run_sweep(const SweepSpec& sweep, const SweepOptions& opt) {
  if (opt.threads < 1 || opt.threads > 1024) throw InputError("--threads", "must be in [1, 1024]");
  auto say = [&](const std::string& s) {
    if (opt.progress) opt.progress(s);
  };
  const bool fresh = !std::filesystem::exists(opt.db_path);
  ResultsDatabase db(opt.db_path);  // refuses an unwritable path or a file that is not a database
  // a sweep may start its database from nothing, and says so first
  if (fresh)
    say(opt.db_path +
        " does not exist yet: " + (opt.dry_run ? "a sweep would start it from nothing" : "starting it from nothing"));
  if (const std::size_t n = opt.dry_run ? 0 : db.remove_abandoned())
    say("removed " + std::to_string(n) + " unfinished record folder(s) of writers killed mid-write");
  if (!opt.dry_run) std::filesystem::create_directories(checkpoint_dir(opt));  // a dry run writes nothing
  // what is done already: in this database, or in the read-only ones (a shard skips what the
  // merged database holds)
  // (each a probe of the job's folder in the db/2 layout: it costs the jobs, not the database)
  std::vector<std::function<bool(const std::string&)>> done = {completed_lookup(opt.db_path)};
  for (const std::string& p : opt.done_db_paths) done.push_back(completed_lookup(p));
  SweepReport rep;
  rep.jobs = sweep.jobs.size();
  std::vector<const SweepJob*> queue;
  for (const SweepJob& j : sweep.jobs) {
    if (std::any_of(done.begin(), done.end(), [&](const auto& completed) { return completed(j.key); })) {
      ++rep.skipped;
      continue;
    }
    queue.push_back(&j);
  }
  std::stable_sort(queue.begin(), queue.end(),
                   [](const SweepJob* a, const SweepJob* b) { return a->predicted_cost > b->predicted_cost; });
  say(std::to_string(rep.jobs) + " jobs, " + std::to_string(rep.skipped) + " already completed in " + db.path() + ", " +
      std::to_string(queue.size()) + " to run on " + std::to_string(opt.threads) + " threads");
  if (opt.dry_run) {
    for (const SweepJob* j : queue) {
      char buf[64];
      std::snprintf(buf, sizeof buf, ": %.3g particle-steps", j->predicted_cost);
      say("  " + describe(*j) + buf);
    }
    return rep;
  }

  std::mutex m;
  std::condition_variable done_cv;
  // progress: each job's fraction done, and the predicted cost of what is finished
  std::vector<std::atomic<double>> progress(sweep.jobs.size());
  // and each job's counters, watched while it runs: its predicted cost, then its first steps' rate
  std::vector<RunCounters> counters(sweep.jobs.size());
  std::map<const SweepJob*, std::unique_ptr<RunWatch>> watches;
  const SweepJob* queue_base = sweep.jobs.data();
  std::vector<const SweepJob*> running;
  double total_cost = 0.0;
  for (const SweepJob* j : queue) total_cost += j->predicted_cost;
  SweepProgress sweep_progress(total_cost);
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  auto last_report = std::chrono::steady_clock::now();
  int free_threads = opt.threads;
  std::size_t next = 0, finished = 0;
  std::vector<std::thread> workers;
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_lock<std::mutex> lock(m);
  while (finished < queue.size()) {
    // start jobs while threads are idle: one each while the queue is long, a share at the end
    if (stop_requested().load() && next < queue.size()) {  // a signal: start nothing more
      finished += queue.size() - next;
      rep.interrupted += queue.size() - next;
      next = queue.size();
    }
    if (!rep.db_error.empty() && next < queue.size()) {  // results can no longer be saved: stop
      finished += queue.size() - next;
      rep.not_started += queue.size() - next;
      next = queue.size();
    }
    while (free_threads > 0 && next < queue.size()) {
      const std::size_t waiting = queue.size() - next;
      const int share = std::max(1, static_cast<int>(static_cast<std::size_t>(free_threads) / waiting));
      const SweepJob* job = queue[next++];
      free_threads -= share;
      running.push_back(job);
      const std::string checkpoint = checkpoint_path(checkpoint_dir(opt), job->key);
      if (std::filesystem::exists(checkpoint)) say("resuming " + describe(*job) + " from its checkpoint");
      const std::size_t index = static_cast<std::size_t>(job - queue_base);
      watches[job] = std::make_unique<RunWatch>(job->spec, counters[index]);
      say("starting " + describe(*job) + " on " + std::to_string(share) + " thread(s): " + watches[job]->prediction());
      workers.emplace_back([&, job, share, checkpoint] {
        double wall = 0.0;
        const nlohmann::json rec = run_job(*job, share, checkpoint, opt.checkpoint_interval_s,
                                           &progress[static_cast<std::size_t>(job - queue_base)],
                                           &counters[static_cast<std::size_t>(job - queue_base)], wall);
        std::string db_error;
        const bool interrupted = rec["status"] == "interrupted";
        try {
          if (!interrupted) db.put(job->key, rec);
        } catch (const std::exception& e) {
          db_error = e.what();
        }
        std::lock_guard<std::mutex> g(m);
        free_threads += share;
        ++finished;
        sweep_progress.finish(static_cast<std::size_t>(job - queue_base), job->predicted_cost);
        running.erase(std::find(running.begin(), running.end(), job));
        watches.erase(job);
        rep.busy_thread_s += wall * share;
        const bool ok = rec["status"] == "completed" && db_error.empty();
        (interrupted ? rep.interrupted : ok ? rep.completed : rep.failed) += 1;
        if (!db_error.empty()) {  // e.g. a full disk: the database was left as it was
          rep.unsaved += 1;
          if (rep.db_error.empty()) rep.db_error = db_error;
        }
        char buf[96];
        std::snprintf(buf, sizeof buf, "[%zu/%zu] ", finished, queue.size());
        const std::string outcome = ok            ? ": completed"
                                    : interrupted ? ": stopped: " + rec.value("error", "")
                                                  : ": FAILED: " + rec.value("error", db_error);
        say(buf + describe(*job) + outcome + " in " + std::to_string(wall) + " s on " + std::to_string(share) +
            " thread(s)");
        done_cv.notify_all();
      });
    }
    done_cv.wait_for(lock, std::chrono::seconds(1));
    // each running job, once: the wall time predicted from the rate of its first steps
    for (const SweepJob* j : running)
      if (auto w = watches.find(j); w != watches.end())
        for (auto line : {w->second->first_rate(std::chrono::steady_clock::now()),
                          w->second->phase_rate(std::chrono::steady_clock::now())})
          if (line) {
            if (tty && opt.progress) std::fprintf(stderr, "\r\033[K");
            say(describe(*j) + ": " + *line);
          }
    // each running job's fraction, every second (the first one seen is where a resumed job started)
    for (const SweepJob* j : running) {
      const std::size_t index = static_cast<std::size_t>(j - queue_base);
      sweep_progress.observe(index, progress[index].load(), j->predicted_cost);
    }
    // a live line on a terminal, a plain line every 30 s otherwise: done/total, running jobs
    // with their progress, and an ETA from the cost model and this invocation's throughput
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_report).count();
    if (opt.progress && finished < queue.size() && since >= (tty ? 1.0 : 30.0)) {
      last_report = now;
      std::string line = "[" + std::to_string(finished) + "/" + std::to_string(queue.size()) + " done]";
      for (const SweepJob* j : running) {
        const double f = progress[static_cast<std::size_t>(j - queue_base)].load();
        char buf[64];
        std::snprintf(buf, sizeof buf, " I=%g K=%g %.0f%%", j->spec.inertial_number, j->spec.softness, 100.0 * f);
        line += buf;
      }
      const double elapsed = std::chrono::duration<double>(now - t0).count();
      const double eta = sweep_progress.eta_s(elapsed);
      line += "; ETA " + (eta >= 0.0 ? human_duration(eta) : std::string("unknown"));
      if (tty)
        std::fprintf(stderr, "\r%-150s", line.c_str());
      else
        opt.progress(line);
      if (tty) std::fflush(stderr);
    }
  }
  if (tty && opt.progress) std::fprintf(stderr, "\n");
  lock.unlock();
  for (auto& w : workers) w.join();
  rep.makespan_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rep.efficiency = rep.makespan_s > 0 ? rep.busy_thread_s / (rep.makespan_s * opt.threads) : 0.0;
  return rep;
}

}  // namespace grainflow
