// The checks every integrator makes once per call (never per degree of freedom): spans of the
// right length that do not overlap, a usable dt, calls in the order prime, (predict,
// correct)*, and a saved internal state that belongs to this kind of integrator and this
// number of degrees of freedom.
#pragma once

#include <cmath>
#include <cstddef>
#include <functional>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "integrate/integrator.h"

namespace kerf {

class StepSequence {
 public:
  StepSequence(std::string_view integrator, size_t dofs) : name_(integrator), dofs_(dofs) {}

  void check_size(std::string_view call, std::string_view array, size_t size) const {
    if (size == dofs_) return;
    std::ostringstream s;
    s << name_ << "." << call << ": " << array << " has " << size
      << " entries; the integrator was built for " << dofs_ << " degrees of freedom";
    throw std::invalid_argument(s.str());
  }

  // q, v and a of a call all sized for this integrator.
  void check_state_sizes(std::string_view call, size_t q, size_t v, size_t a) const {
    check_size(call, "q", q);
    check_size(call, "v", v);
    check_size(call, "a", a);
  }

  // The step loops promise the compiler (__restrict) that q, v and a do not overlap.
  void check_distinct(std::string_view call, std::span<const double> x,
                      std::span<const double> y) const {
    const std::less<const double*> before;
    if (x.empty() || y.empty() || before(x.data() + x.size() - 1, y.data()) ||
        before(y.data() + y.size() - 1, x.data())) {
      return;
    }
    std::ostringstream s;
    s << name_ << "." << call << ": q, v and a must be separate arrays; two of them overlap";
    throw std::invalid_argument(s.str());
  }

  void on_prime() { phase_ = Phase::kReady; }

  // Saved states begin with a header: a tag for the integrator kind (never 0, so that a
  // zeroed buffer is refused) and the number of degrees of freedom.
  static constexpr size_t kHeaderSize = 2;
  static double tag_of(IntegratorKind kind) { return 1.0 + static_cast<double>(kind); }
  void write_header(IntegratorKind kind, double* out) const {
    out[0] = tag_of(kind);
    out[1] = static_cast<double>(dofs_);
  }
  // A saved state's header and size, and that every value is finite (a state is finite while
  // a run goes: the guard stops a run at the first value that is not); throws
  // std::invalid_argument naming the entry, and changes nothing.
  void check_restore(IntegratorKind kind, std::span<const double> state, size_t expected_size) const {
    std::ostringstream s;
    s.precision(17);
    s << "checkpoint: integrator_state";
    if (state.size() != expected_size) {
      s << " has " << state.size() << " values; a " << name_ << " integrator of " << dofs_
        << " degrees of freedom keeps " << expected_size;
    } else if (state[0] != tag_of(kind)) {
      s << "[0] = " << state[0] << " is not the tag of a " << name_ << " integrator (" << tag_of(kind) << ")";
    } else if (state[1] != static_cast<double>(dofs_)) {
      s << "[1] = " << state[1] << " degrees of freedom; this " << name_ << " integrator has " << dofs_;
    } else {
      for (size_t k = kHeaderSize; k < state.size(); ++k) {
        if (std::isfinite(state[k])) continue;
        s << "[" << k << "] = " << state[k] << " is not finite";
        throw std::invalid_argument(s.str());
      }
      return;
    }
    throw std::invalid_argument(s.str());
  }
  void on_restore(IntegratorKind kind, std::span<const double> state, size_t expected_size) {
    check_restore(kind, state, expected_size);
    phase_ = Phase::kReady;
  }

  void on_predict(double dt) {
    check_dt("predict", dt);
    if (phase_ != Phase::kReady) {
      fail_order(phase_ == Phase::kUnprimed ? "predict() before prime() or a restore"
                                            : "predict() twice without correct()");
    }
    phase_ = Phase::kPredicted;
    step_dt_ = dt;
  }

  void on_correct(double dt) {
    check_dt("correct", dt);
    if (phase_ != Phase::kPredicted) fail_order("correct() without predict()");
    if (dt != step_dt_) {
      std::ostringstream s;
      s.precision(17);
      s << name_ << ".correct: dt = " << dt << " differs from the dt = " << step_dt_
        << " of the predict() it completes";
      throw std::invalid_argument(s.str());
    }
    phase_ = Phase::kReady;
  }

  // A checkpoint taken between predict() and correct() could not be resumed from q and v,
  // which then hold the predicted state.
  void on_save() const {
    if (phase_ == Phase::kPredicted) fail_order("internal_state() between predict() and correct()");
  }

 private:
  enum class Phase { kUnprimed, kReady, kPredicted };

  void check_dt(std::string_view call, double dt) const {
    if (std::isfinite(dt) && dt > 0.0) return;
    std::ostringstream s;
    s.precision(17);
    s << name_ << "." << call << ": dt = " << dt << " is out of range; allowed (0, inf)";
    throw std::invalid_argument(s.str());
  }

  [[noreturn]] void fail_order(std::string_view what) const {
    std::ostringstream s;
    s << name_ << ": " << what << "; a step is predict(), forces, correct()";
    throw std::logic_error(s.str());
  }

  std::string_view name_;
  size_t dofs_;
  Phase phase_ = Phase::kUnprimed;
  double step_dt_ = 0.0;
};

}  // namespace kerf
