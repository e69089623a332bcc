// `kerf-sim accuracy [--json] [--out DIR] [--quick]`: the work-precision report. Every case is
// run with each integrator over a ladder of time steps, t_c/10 to t_c/640, and compared with
// a reference: the closed form where there is one, else Gear at t_c/5120. Each run reports
// its error, wall time and steps per second; DIR gets accuracy.csv and accuracy.png.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "cases/impacts.h"
#include "cases/shear_cell.h"
#include "cli/commands.h"
#include "cli/plot.h"
#include "kerf/util/format.h"

namespace kerf::cli {

namespace {

struct Row {
  std::string case_name;
  std::string scheme;
  std::string error_name;
  double steps_per_tc = 0.0;
  double dt = 0.0;
  double error = 0.0;
  double wall_s = 0.0;
  double steps_per_s = 0.0;
  bool stable = true;
  std::string note;
};

// Wall time of one run: the median of enough repetitions to last 20 ms.
template <class Run>
double median_seconds(Run&& run, long long& steps) {
  std::vector<double> times;
  double total = 0.0;
  while (times.size() < 3 || (total < 0.02 && times.size() < 50)) {
    const auto start = std::chrono::steady_clock::now();
    steps = run();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    times.push_back(s);
    total += s;
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

// --- the cases -----------------------------------------------------------------------------

struct Case {
  std::string name;
  std::string error_name;
  double contact_time;                              // the engine's t_c for this case
  std::function<double(IntegratorKind, double)> measure;  // (scheme, dt) -> observable
  std::function<long long(IntegratorKind, double)> run;   // the same run, returning steps
  double reference;                                 // the observable's reference value
  bool relative;                                    // error relative to |reference|
  std::string reference_note;
};

double impact_tc(const ImpactSpec& spec) {
  const ImpactCase c = make_impact(spec);
  return World(c.bodies, c.options).time_step_choice().contact_time;
}

Case impact_case(bool corner) {
  ImpactSpec spec;
  spec.corner_first = corner;
  Case c;
  c.name = corner ? "corner_impact" : "flat_impact";
  c.error_name = "restitution_error";
  c.contact_time = impact_tc(spec);
  // Where within a step the contact starts changes the result by O(dt) (the dashpot force
  // jumps at onset), so the observable is averaged over eight onset phases.
  c.measure = [spec](IntegratorKind k, double dt) {
    ImpactSpec s = spec;
    s.integrator = k;
    s.time_step = dt;
    double sum = 0.0;
    for (int phase = 0; phase < 8; ++phase) {
      s.initial_gap = spec.initial_gap + phase / 8.0 * spec.speed * dt;
      sum += run_impact(s).restitution;
    }
    return sum / 8.0;
  };
  c.run = [spec](IntegratorKind k, double dt) {
    ImpactSpec s = spec;
    s.integrator = k;
    s.time_step = dt;
    return run_impact(s).steps;
  };
  c.relative = true;
  if (!corner) {
    c.reference = flat_impact_closed_form(spec).restitution;
    c.reference_note = "closed form of the linear spring-dashpot";
  } else {
    c.reference = c.measure(IntegratorKind::kGear5, c.contact_time / 5120);
    c.reference_note = "gear5 at t_c/5120";
  }
  return c;
}

// The shear cell's observable is its whole state: the reference is a trajectory, and the
// error is the RMS distance of the grains from it, in grain sizes, after 5 t_c.
struct ShearTrajectory {
  std::vector<Vec2> positions;
};

Case shear_case(std::vector<Vec2>& reference_positions) {
  ShearCellSpec spec;
  spec.grains = 40;
  const ShearCell cell0 = make_shear_cell(spec);
  const double tc = World(cell0.bodies, cell0.options).time_step_choice().contact_time;
  const double horizon = 5.0 * tc;
  auto simulate = [spec, horizon](IntegratorKind k, double dt, std::vector<Vec2>* out) {
    ShearCellSpec s = spec;
    s.integrator = k;
    s.time_step = dt;
    const ShearCell cell = make_shear_cell(s);
    World w(cell.bodies, cell.options);
    const long long steps = std::llround(horizon / dt);
    for (long long n = 0; n < steps; ++n) w.step();
    if (out != nullptr) {
      out->clear();
      for (int i = cell.first_grain; i < w.body_count(); ++i) out->push_back(w.position(i));
    }
    return steps;
  };
  simulate(IntegratorKind::kGear5, tc / 5120, &reference_positions);
  Case c;
  c.name = "shear_cell_40";
  c.error_name = "trajectory_error";
  c.contact_time = tc;
  const double length = cell0.options.window.length;
  c.measure = [simulate, &reference_positions, length, spec](IntegratorKind k, double dt) {
    std::vector<Vec2> p;
    simulate(k, dt, &p);
    double sum = 0.0;
    for (size_t i = 0; i < p.size(); ++i) {
      double dx = p[i].x - reference_positions[i].x;
      dx -= length * std::nearbyint(dx / length);
      const double dy = p[i].y - reference_positions[i].y;
      sum += dx * dx + dy * dy;
    }
    return std::sqrt(sum / p.size()) / spec.grain_size;
  };
  c.run = [simulate](IntegratorKind k, double dt) { return simulate(k, dt, nullptr); };
  c.reference = 0.0;
  c.relative = false;
  c.reference_note = "gear5 at t_c/5120, RMS grain displacement after 5 t_c in grain sizes";
  return c;
}

void write_csv(const std::filesystem::path& path, const std::vector<Row>& rows) {
  std::ofstream f(path);
  f << "case,scheme,error_name,steps_per_tc,dt_s,error,wall_s,steps_per_s,stable,note\n";
  for (const Row& r : rows) {
    f << r.case_name << ',' << r.scheme << ',' << r.error_name << ',' << format_number(r.steps_per_tc) << ','
      << format_number(r.dt) << ',' << format_number(r.error) << ',' << format_number(r.wall_s) << ','
      << format_number(r.steps_per_s) << ',' << (r.stable ? "true" : "false") << ",\"" << r.note << "\"\n";
  }
}

void print_json(const std::vector<Row>& rows) {
  std::printf("[");
  for (size_t k = 0; k < rows.size(); ++k) {
    const Row& r = rows[k];
    std::printf("%s\n {\"case\": \"%s\", \"scheme\": \"%s\", \"error_name\": \"%s\", \"steps_per_tc\": %s, "
                "\"dt_s\": %s, \"error\": %s, \"wall_s\": %s, \"steps_per_s\": %s, \"stable\": %s}",
                k ? "," : "", r.case_name.c_str(), r.scheme.c_str(), r.error_name.c_str(),
                format_number(r.steps_per_tc).c_str(), format_number(r.dt).c_str(),
                r.stable ? format_number(r.error).c_str() : "null", format_number(r.wall_s).c_str(),
                format_number(r.steps_per_s).c_str(), r.stable ? "true" : "false");
  }
  std::printf("\n]\n");
}

}  // namespace

int run_accuracy(int argc, char** argv) {
  bool json = false, quick = false;
  std::filesystem::path out = ".";
  for (int k = 0; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--json") {
      json = true;
    } else if (a == "--quick") {
      quick = true;
    } else if (a == "--out" && k + 1 < argc) {
      out = argv[++k];
    } else {
      std::fprintf(stderr, "kerf-sim accuracy: unknown option '%s'\nusage: kerf-sim accuracy [--json] [--out DIR] [--quick]\n", a.c_str());
      return 2;
    }
  }
  std::filesystem::create_directories(out);
  const std::vector<double> ladder = quick ? std::vector<double>{10, 40, 160}
                                           : std::vector<double>{10, 20, 40, 80, 160, 320, 640};
  std::vector<Vec2> shear_reference;
  std::vector<Case> cases = {impact_case(false), impact_case(true)};
  if (!quick) cases.push_back(shear_case(shear_reference));

  std::vector<Row> rows;
  for (const Case& c : cases) {
    for (IntegratorKind k : {IntegratorKind::kGear5, IntegratorKind::kVelocityVerlet}) {
      for (double n : ladder) {
        Row r;
        r.case_name = c.name;
        r.scheme = std::string(integrator_name(k));
        r.error_name = c.error_name;
        r.steps_per_tc = n;
        r.dt = c.contact_time / n;
        r.note = c.reference_note;
        try {
          const double value = c.measure(k, r.dt);
          r.error = std::abs(value - c.reference) / (c.relative ? std::abs(c.reference) : 1.0);
          long long steps = 0;
          r.wall_s = median_seconds([&] { return c.run(k, r.dt); }, steps);
          r.steps_per_s = steps / r.wall_s;
        } catch (const SimulationError& e) {
          r.stable = false;
          r.note = std::string("unstable: ") + e.quantity();
        }
        rows.push_back(r);
        if (!json) {
          std::fprintf(stderr, "%-15s %-16s t_c/%-4g %-18s %12s  %10.3g s  %10.3g steps/s%s\n",
                       r.case_name.c_str(), r.scheme.c_str(), n, r.error_name.c_str(),
                       r.stable ? format_number(r.error).c_str() : "unstable", r.wall_s, r.steps_per_s,
                       r.stable ? "" : (" (" + r.note + ")").c_str());
        }
      }
    }
  }
  const std::filesystem::path csv = out / "accuracy.csv";
  write_csv(csv, rows);
  const std::filesystem::path png = out / "accuracy.png";
  const std::string plot_error = plot_with_python("kerf.plots.accuracy", {csv.string(), png.string()});
  if (json) {
    print_json(rows);
  } else {
    std::printf("wrote %s\n", csv.c_str());
  }
  if (!plot_error.empty()) {
    std::fprintf(stderr, "kerf-sim accuracy: no plot: %s\n", plot_error.c_str());
  } else if (!json) {
    std::printf("wrote %s\n", png.c_str());
  }
  return 0;
}

}  // namespace kerf::cli
