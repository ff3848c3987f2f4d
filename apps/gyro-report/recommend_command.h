// gyro-report recommend and gyro-report predict: the N (and sample interval)
// to choose, and the drift slope the paper's protocol should measure, from
// the gyro's noise terms (gyro/prediction.h).
//
// The noise terms come from `--allan-json FILE` (what `gyro-report allan
// --json` wrote), or the datasheet (white noise 0.005 deg/s/sqrt(Hz) only),
// or the virtual rig's sensor model (`--rig-model`), with any of
// `--arw/--bias-instability/--rrw` (deg/sqrt(h), deg/h, deg/h/sqrt(h))
// overriding one term. The mean slope is the closed form; the expected
// maximum over the rounds is a seeded Monte Carlo on the shared sensor model.
#pragma once

namespace gyro::report {

/// Runs `gyro-report recommend ...` (argv[0] is "recommend"). Exit code: 0
/// success, 1 bad input (message on stderr), 2 usage error.
int run_recommend(int argc, char** argv);

/// Runs `gyro-report predict ...` (argv[0] is "predict"): the predicted mean
/// and expected maximum slope for a list of N at 5 ms beside the paper's
/// measured values. Exit codes as run_recommend.
int run_predict(int argc, char** argv);

}  // namespace gyro::report
