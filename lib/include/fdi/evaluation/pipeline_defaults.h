// The options of the design-and-evaluation pipeline (`fdi pipeline`) derived from the model and
// the scenario: what a user would otherwise pick by hand for `fdi select` and `fdi thresholds`.
// Every rule is general (no plant-specific constant); each derived value carries its reason.
//
//   T        the fault time scale: the shortest fault episode of the scenario (step, expression:
//            min(end, duration) - start; ramp: its rise; intermittent: duty x period); the
//            scenario's duration when it has no fault.
//   poles    every residual pole at p = -5 / T (time constant T/5: a residual settles to e^-5 <
//            1 % of its step response within one fault episode, so one fault's response has
//            died out before the next one), at most 0.1 / ts in magnitude (ten samples per time
//            constant); a discrete model takes z = exp(p ts).
//   output scales N_y (fault normalisation, Ho & Ossmann 2014 IV.C: "the outputs' maximum
//            values in normal operation"): the peak |y_k(t)| of a nominal, noise-free, fault-free
//            run of the scenario (its normal operation). An output the scenario leaves at rest
//            (peak <= tol::fd_weak x the largest peak) has no normal range of its own: it takes
//            the largest peak of the outputs measured in the same unit (the model's [units]);
//            with none, the faults are not normalised (raw units).
//   ranking  by the noise-aware margin (noise_margin.h) for the scenario: its noise, input
//            peaks and fault sizes (a scenario is always given here).
//   evaluation filter  Ho & Ossmann eq. 6 with alpha = 0, beta = 1, gamma = 3 / T (time constant
//            T/3: 95 % of a step within one episode; slower than the residual, 0.6 |p|, so it
//            averages the residual's noise without lagging its response by more than T/3).
//   hold     the residual's time constant 1 / |p| (at least 2 ts): a decision bit persists as
//            long as the residual needs to settle.
//   isolation delay  2 / |p| (at least 2 ts): the residuals of one fault cross their thresholds
//            within about two residual time constants of each other, so a candidate set that
//            lasts less is an onset or clearing transient.
//   thresholds  Monte Carlo, Gumbel quantile for a per-run false-alarm probability of 1e-3
//            (thresholds.h), nearest-signature (Hamming) decision.
// The scenario's faults are "steps" when every one is piecewise constant (shape step or
// intermittent): their detection rests on the DC gain, so a selected generator must not have a
// normalised DC fault gain below tol::fd_weak for a fault of its signature (dc_blind_faults): the
// pipeline's guard on the final generators, after `fdi select` has already left out every
// candidate blind at DC relative to its own H-inf gain (fdi/selection/dc_blindness.h).
// Cost: one noise-free simulation of the scenario.
//
// A reconstruction (observer) design has no residual pole to choose: its evaluation default is
// a low-pass evaluation filter (observer_filter), the default of `fdi thresholds` for every
// observer row whose evaluation is the plain |f_hat|:
//   filter   Ho & Ossmann eq. 6 on |f_hat| with alpha = 0, beta = gamma (unit DC gain: J and the
//            threshold are in the fault's units), gamma = sigma / 5, sigma the observer's bandwidth:
//            the slowest decay rate of its error poles (-Re p, or -ln|z| / ts). The fault reaches
//            f_hat = f - e_f without dynamics (Tan & Habib: e_f = -W T_r C e does not depend on f), so
//            the filter lags nothing the observer would not; what it removes is the noise of e_f,
//            whose slowest part stays correlated for 1 / sigma: J averages five of those time
//            constants, so that the fault-free J fluctuates little and a fault is not a threshold
//            crossing per noise excursion. With a scenario that has faults, also gamma <= 3 / T (the
//            nullspace rule above, T the shortest fault episode): J then averages |f_hat| over a
//            third of an episode, which carries it over the zero crossings of a slowly varying
//            (incipient) fault, so that one episode is one detection. gamma <= 0.1 / ts (ten
//            samples per time constant); an observer without a stable state (order 0) takes the
//            other bounds alone.
//   hold     the observer's slowest time constant 1 / sigma (at least 2 ts; 2 ts without a state),
//            as the residual's 1/|p| above: J falling through its threshold at the end of an
//            episode chatters for a few samples, which would count as new onsets (false alarms);
//            set when the design's hold is 0 and --hold is not given.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "fdi/evaluation/scenario.h"
#include "fdi/synthesis/residual_generator.h"

namespace fdi {

class Model;

// One derived option, as it is passed to the command and why.
struct DerivedOption {
  std::string command;  // "select" or "thresholds"
  std::string option;   // e.g. "--sdeg"
  std::string value;    // its command-line value
  std::string why;
};

struct PipelineDefaults {
  double fault_time_scale = 0.0;      // T [s]
  std::string time_scale_from;        // the fault that sets T (or "duration")
  bool step_faults = false;           // every scenario fault piecewise constant
  std::vector<double> output_scale;   // N_y per output (empty: faults not normalised)
  std::vector<std::string> scale_from;  // per output: "peak" or the output whose peak it takes
  double pole = 0.0;                  // continuous-time residual pole p [1/s]
  double sdeg = 0.0;                  // as --sdeg: p, or exp(p ts) for a discrete model
  double filter_gamma = 0.0;          // evaluation filter gamma [1/s]
  double hold = 0.0, isolation_delay = 0.0;  // [s]
  double false_alarm = 1e-3;          // per unseen run
  std::vector<DerivedOption> options;  // every option above, in command order
};

// The scenario must have been checked against the model (check_scenario). InputError from the
// simulation (e.g. an unstable closed loop); std::invalid_argument when ts <= 0.
PipelineDefaults pipeline_defaults(const Model& model, const Scenario& scenario);

// True when every fault of the scenario is piecewise constant (step or intermittent); false
// without faults.
bool step_faults(const Scenario& scenario);

// The fault time scale T of the scenario and the name of the fault that sets it ("duration"
// without a fault of finite, positive extent).
std::pair<double, std::string> fault_time_scale(const Scenario& scenario);

// A fault of a generator's signature with a DC gain below tol (the generator is blind to it as a step).
struct BlindFault {
  std::size_t generator = 0;  // index into the lists given
  std::size_t fault = 0;
  double gain = 0.0;
};
// |R_fj(0)| per fault j of fp: the DC gain from fault j to the residual of Q (Q's inputs named as
// signals of fp.reads, outputs of fp first), the 2-norm over the residual's rows; NaN when a DC
// gain does not exist (a pole at s = 0 or z = 1). std::invalid_argument when Q reads a signal fp
// does not have.
std::vector<double> dc_fault_gain(const StateSpace& Q, const FaultPlant& fp);
// signatures[g][j] in {0, 1}, dc_gain[g][j] the normalised DC fault gain |R_fj(0)|; tol <= 0: tol::fd_weak.
// A NaN gain (no DC gain: a pole at DC, e.g. a fault through an integrator) is not blind.
// std::invalid_argument on a size mismatch.
std::vector<BlindFault> dc_blind_faults(const std::vector<std::vector<int>>& signatures,
                                        const std::vector<std::vector<double>>& dc_gain, double tol = 0.0);

// The evaluation filter of a reconstruction observer (the rule above): filter:0,gamma,gamma.
struct ObserverFilter {
  double gamma = 0.0;  // [1/s]
  double decay = 0.0;  // sigma, the slowest decay rate of the observer's poles [1/s]; 0: no state
  double hold = 0.0;   // the decision hold [s]
  std::string why;     // the rule with its numbers
};
// observer: the observer's system (continuous, or discrete at its own ts); ts: the sample time of
// the evaluation (> 0); fault_time_scale: T of the scenario's faults (fault_time_scale()), <= 0
// when the scenario has none. std::invalid_argument when ts <= 0 or the observer has a pole that
// does not decay (an unstable or marginally stable observer has no bandwidth).
ObserverFilter observer_filter(const StateSpace& observer, double ts, double fault_time_scale = 0.0);

// The text of a scenario file with its [[faults]] tables removed (the fault-free copy the
// thresholds and the false-alarm check run). The copy is parsed again (base_dir as for the
// original): InputError(file, key, ...) when it still has faults (e.g. an inline `faults = [...]`)
// or reads a CSV file (a copy elsewhere could not find it): give the fault-free scenario then.
std::string fault_free_scenario_text(std::string_view toml, const std::string& file, const std::string& base_dir);

}  // namespace fdi
