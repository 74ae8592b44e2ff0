//! Simulation runs: scenarios, truth and sensor outputs, Monte Carlo runs.
