#include "inprocess.hpp"

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "kairos/agent/pilot.hpp"
#include "kairos/node/common.hpp"
#include "kairos/node/exit_codes.hpp"
#include "kairos/mcap/foxglove_view.hpp"
#include "kairos/mcap/kairos_recording.hpp"
#include "kairos/record/metrics_json.hpp"
#include "kairos/record/recorder.hpp"
#include "kairos/sweep/command_delay.hpp"
#include "kairos/wire/wire.hpp"
#include "kairos/world/world.hpp"
#include "replan_inprocess.hpp"

namespace kairos::launch {

RunSetup resolve(const scenario::Scenario& s, const RunOptions& o) {
  RunSetup r{};
  r.agents = o.agents ? o.agents : s.default_agents;
  r.seed = o.has_seed ? o.seed : s.seed;
  r.steps = scenario::last_step(s);
  r.log_every = scenario::log_every(s, o.log_hz, r.agents);
  return r;
}

bool render_plot(const std::string& dir) {
  const char* script_env = std::getenv("KAIROS_PLOT_SCRIPT");
  return run_plot_script(script_env ? script_env : node::data_dir() + "/plot_run.py", {dir}, "plot.png");
}

bool run_plot_script(const std::string& script_arg, const std::vector<std::string>& args, const std::string& product) {
  const char* py_env = std::getenv("KAIROS_PYTHON");
  const std::string py = py_env ? py_env : "/usr/bin/python3";
  const std::string script = script_arg.find('/') == std::string::npos ? node::data_dir() + "/" + script_arg : script_arg;
  std::vector<const char*> argv{py.c_str(), script.c_str()};
  for (const std::string& a : args) argv.push_back(a.c_str());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return false;
  if (pid == 0) {
    execv(py.c_str(), const_cast<char* const*>(argv.data()));
    _exit(127);
  }
  int status = 0;
  // Bounded: a plot of a large run takes seconds; never wait forever.
  for (int i = 0; i < 1200; ++i) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) {
      if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return true;
      std::fprintf(stderr, "kairos: warning: %s not written (%s %s failed; install python3-matplotlib: scripts/setup-deps.sh)\n",
                   product.c_str(), py.c_str(), script.c_str());
      return false;
    }
    usleep(100000);
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  std::fprintf(stderr, "kairos: warning: plotting took over 120 s and was stopped; %s not written, the data is complete\n",
               product.c_str());
  return false;
}

int run_inprocess(const scenario::Scenario& s, const RunOptions& o, const std::atomic<bool>& stop) {
  const RunSetup rs = resolve(s, o);
  const auto initial = scenario::initial_states(s, rs.agents, rs.seed);
  const plan::PlanResult plans = scenario::make_plans(s, initial);
  world::World world(scenario::world_config(s, initial, rs.seed));
  std::vector<agent::Pilot> pilots;
  pilots.reserve(rs.agents);
  // The pilots stretch a re-plan's transition by the planner's own envelope.
  const agent::ReplanLimits limits{s.catch_mission.accel_max_mps2};
  for (const auto& vp : plans.vehicles) pilots.emplace_back(s.controller, vp, limits);

  record::RecorderOptions ro;
  ro.csv_path = o.out_dir + "/trajectory.csv";
  ro.log_every = rs.log_every;
  ro.dt_s = s.dt_s;
  record::Recorder recorder(plans.vehicles, ro);
  InprocessReplan replan(s, rs.agents, plans, recorder, o.out_dir);
  // run.mcap: the channels a DDS run carries, log and publish time = sim time.
  std::optional<mcap::KairosRecording> mcap_out;
  std::optional<mcap::FoxgloveView> view;  // the Foxglove channels beside the raw ones
  if (o.record) {
    mcap_out.emplace(o.out_dir + "/run.mcap");
    view.emplace(mcap_out->writer());
    wire::PlanHeader h;
    h.n_vehicles = static_cast<std::uint32_t>(rs.agents);
    for (const auto& vp : plans.vehicles) {
      h.target_w = s.mission == scenario::MissionType::kCatch ? s.catch_mission.target_w : vp.contact_w;
      const auto plan_msg = wire::to_msg(vp, h);
      mcap_out->plan(plan_msg, 0, 0);
      view->plan(plan_msg);
    }
  }

  std::vector<core::VehicleState> truth(rs.agents);
  std::vector<core::Command> commands(rs.agents);
  sweep::CommandDelay delay(rs.agents, o.delay_steps);
  const auto t_start = std::chrono::steady_clock::now();
  auto t_progress = t_start;
  record::ExitReason exit_reason = record::ExitReason::kCompleted;
  for (std::uint64_t k = 0; k <= rs.steps; ++k) {
    if (stop.load(std::memory_order_relaxed)) {
      exit_reason = record::ExitReason::kInterrupted;
      break;
    }
    const double t = world.time_s();
    const auto& measured = world.measure();
    replan.step(k, world, pilots);
    for (std::size_t i = 0; i < rs.agents; ++i) {
      commands[i] = replan.removed(i) ? core::Command{} : pilots[i].update(t, s.dt_s, measured[i]);
      truth[i] = world.truth(i);
    }
    recorder.record(k, truth, measured, commands);
    if (mcap_out) {
      const auto t_ns = static_cast<std::uint64_t>(std::llround(t * 1e9));
      for (std::size_t i = 0; i < rs.agents; ++i) {
        const auto id = static_cast<std::uint32_t>(i);
        const auto state_msg = wire::to_msg(id, k, t, measured[i]);
        const auto command_msg = wire::to_msg(id, k, commands[i]);
        mcap_out->state(state_msg, t_ns, t_ns);
        mcap_out->command(command_msg, t_ns, t_ns);
        view->state(state_msg);
        view->command(command_msg);
      }
      view->tick(t_ns);
      if (k % 20 == 0 || k == rs.steps)
        for (std::size_t c = 0; c < wire::swarm_chunks(rs.agents); ++c)
          mcap_out->swarm(wire::to_swarm_chunk(static_cast<std::uint32_t>(c), k, t, truth), t_ns, t_ns);
    }
    if (k < rs.steps) world.step(delay.apply(commands));
    if (o.progress && (k & 1023) == 0) {
      const auto now = std::chrono::steady_clock::now();
      if (now - t_progress > std::chrono::seconds(2)) {
        t_progress = now;
        const double wall = std::chrono::duration<double>(now - t_start).count();
        std::fprintf(stderr, "\rkairos: t = %.1f / %.1f s, %.2fx real time   ", t, s.duration_s, t / wall);
      }
    }
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (o.progress) std::fprintf(stderr, "\n");

  if (mcap_out) mcap_out->close();
  record::RunMetrics m = recorder.finish();
  for (std::size_t i = 0; i < rs.agents; ++i) m.vehicles[i].rejected_commands = world.counters(i).rejected_nonfinite;
  record::RunInfo info;
  info.scenario = s.name;
  info.seed = rs.seed;
  info.agents = rs.agents;
  info.mode = "inprocess";
  info.dds = "none";
  info.wall_s = wall_s;
  info.safety_distance_m = s.mission == scenario::MissionType::kCatch ? s.catch_mission.safety_distance_m : 0.0;
  info.ring_radius_m = plans.ring_radius_m;
  info.planned_min_separation_m = plans.planned_min_separation_m;
  info.t_b_s = s.t_b_s();
  info.exit_reason = exit_reason;
  std::string why;
  info.success = exit_reason == record::ExitReason::kCompleted && record::meets(m, s.success, &why);
  info.failure = exit_reason == record::ExitReason::kCompleted ? why : "interrupted before the end";
  record::write_metrics_json(o.out_dir + "/metrics.json", info, m);
  if (o.plot) render_plot(o.out_dir);

  if (exit_reason == record::ExitReason::kInterrupted) return node::kExitInterrupted;
  return info.success ? node::kExitOk : node::kExitCriteria;
}

}  // namespace kairos::launch
